#pragma once
// An office world as data: axis-aligned wall boxes, vertical cylinders (pillars, the plant pot)
// and small objects on the carpet, with the lighting along the corridors. Generated from a
// layout's seed; the physics (mobile_world.hpp) and the camera (mobile_camera.hpp) both read it.

#include <array>
#include <random>
#include <string>
#include <vector>

#include "pursuit/robots/mobile/mobile_config.hpp"

namespace pursuit::sim {

using Bgr = std::array<double, 3>;

struct WallBox {  // x0 < x1, y0 < y1; from the floor to `height`
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0, height = 1.0;
  Bgr bgr{};
};

enum class ColumnKind { kPillar, kPot, kObject };

struct Column {  // a vertical cylinder standing on the floor
  ColumnKind kind = ColumnKind::kPillar;
  double x = 0, y = 0, radius = 0.1, height = 1.0;
  Bgr bgr{};
  bool ir_visible = true;  // the infra-red ring sees it
  bool collides = true;    // objects on the carpet are driven to, not into: no contact
};

struct Office {
  double width_m = 0, depth_m = 0;
  std::vector<WallBox> walls;
  std::vector<Column> columns;  // pillars and the pot (they collide)
  std::vector<Column> objects;  // interesting objects (targets), never colliding
  Bgr carpet_bgr{};
  double carpet_texture = 0;
  double light_min = 1, light_max = 1, light_period_m = 1;
};

// The layout of `config` (throws std::invalid_argument naming the field when it cannot be built,
// e.g. pillars that do not fit).
Office GenerateOffice(const OfficeLayoutConfig& config);

// Brightness factor at floor point (x, y): varies along x with the layout's period.
double LightAt(const Office& office, double x, double y);

// Distance from (x, y) to the nearest colliding obstacle surface (walls, pillars, pot).
double ClearanceAt(const Office& office, double x, double y);

// Distance from (x, y) to the nearest object on the carpet (infinity when there is none).
double ObjectClearanceAt(const Office& office, double x, double y);

}  // namespace pursuit::sim
