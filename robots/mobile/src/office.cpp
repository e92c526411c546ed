// Office generation. Outer walls enclose width x depth; `partitions` interior walls run along y
// at evenly spaced x, each from one outer wall with a 1.6 m gap at a random place, so every part
// of the room stays reachable. Pillars, the pot and the objects are dropped at random places with
// clearances (tries are bounded; a layout that cannot hold them is an error naming the field).
#include "office.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace pursuit::sim {

namespace {

constexpr double kPartitionGapM = 1.6;
constexpr double kPillarClearanceM = 1.0;  // the robot (0.53 m) passes between any two things
constexpr double kObjectClearanceM = 0.45;
constexpr int kPlacementTries = 2000;

Bgr ToBgr(const std::vector<double>& v, const std::string& field) {
  if (v.size() != 3) throw std::invalid_argument(field + ": needs 3 values (B, G, R)");
  return {v[0], v[1], v[2]};
}

double DistanceToBox(const WallBox& b, double x, double y) {
  const double dx = std::max({b.x0 - x, 0.0, x - b.x1});
  const double dy = std::max({b.y0 - y, 0.0, y - b.y1});
  return std::hypot(dx, dy);
}

}  // namespace

double ClearanceAt(const Office& office, double x, double y) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& w : office.walls) d = std::min(d, DistanceToBox(w, x, y));
  for (const auto& c : office.columns) {
    d = std::min(d, std::hypot(x - c.x, y - c.y) - c.radius);
  }
  return d;
}

double ObjectClearanceAt(const Office& office, double x, double y) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& c : office.objects) d = std::min(d, std::hypot(x - c.x, y - c.y) - c.radius);
  return d;
}

double LightAt(const Office& office, double x, double /*y*/) {
  const double phase = 2.0 * std::numbers::pi * x / office.light_period_m;
  const double mid = (office.light_min + office.light_max) / 2.0;
  const double amplitude = (office.light_max - office.light_min) / 2.0;
  return mid + amplitude * std::cos(phase);
}

Office GenerateOffice(const OfficeLayoutConfig& c) {
  Office o;
  o.width_m = c.width_m;
  o.depth_m = c.depth_m;
  o.carpet_bgr = ToBgr(c.carpet_bgr, "layout.carpet_bgr");
  o.carpet_texture = c.carpet_texture;
  o.light_min = c.light_min;
  o.light_max = c.light_max;
  o.light_period_m = c.light_period_m;
  const Bgr wall = ToBgr(c.wall_bgr, "layout.wall_bgr");
  const Bgr pillar = ToBgr(c.pillar_bgr, "layout.pillar_bgr");
  const Bgr pot = ToBgr(c.pot_bgr, "layout.pot_bgr");
  const Bgr object = ToBgr(c.object_bgr, "layout.object_bgr");
  const double t = c.wall_thickness_m;
  const double h = c.wall_height_m;
  // Outer walls, outside the floor rectangle [0, width] x [0, depth].
  o.walls.push_back({-t, -t, c.width_m + t, 0.0, h, wall});
  o.walls.push_back({-t, c.depth_m, c.width_m + t, c.depth_m + t, h, wall});
  o.walls.push_back({-t, 0.0, 0.0, c.depth_m, h, wall});
  o.walls.push_back({c.width_m, 0.0, c.width_m + t, c.depth_m, h, wall});

  std::mt19937_64 rng(c.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < c.partitions; ++k) {
    const double x = c.width_m * (k + 1) / (c.partitions + 1);
    // A wall across the room with one gap somewhere along it.
    const double gap_start = kPartitionGapM + unit(rng) * (c.depth_m - 3.0 * kPartitionGapM);
    const double gap_end = gap_start + kPartitionGapM;
    if (gap_start > 0.3) o.walls.push_back({x - t / 2, 0.0, x + t / 2, gap_start, h, wall});
    if (gap_end < c.depth_m - 0.3) {
      o.walls.push_back({x - t / 2, gap_end, x + t / 2, c.depth_m, h, wall});
    }
  }

  const auto place = [&](double radius, double clearance, const std::string& what,
                         bool among_objects) {
    for (int i = 0; i < kPlacementTries; ++i) {
      const double x = radius + clearance + unit(rng) * (c.width_m - 2 * (radius + clearance));
      const double y = radius + clearance + unit(rng) * (c.depth_m - 2 * (radius + clearance));
      if (ClearanceAt(o, x, y) - radius < clearance) continue;
      if (among_objects && ObjectClearanceAt(o, x, y) - radius < clearance) continue;
      return std::array<double, 2>{x, y};
    }
    throw std::invalid_argument("layout: no room for " + what + " in a " +
                                std::to_string(c.width_m) + " x " + std::to_string(c.depth_m) +
                                " m office (fewer of them, or a larger width_m/depth_m)");
  };
  for (int k = 0; k < c.pillars; ++k) {
    const auto p = place(c.pillar_radius_m, kPillarClearanceM, "layout.pillars", false);
    Column col{ColumnKind::kPillar, p[0], p[1], c.pillar_radius_m, 2.4, pillar, true, true};
    if (k < c.ir_invisible_pillars) {
      col.ir_visible = false;
      col.bgr = {pillar[0] * 0.45, pillar[1] * 0.45, pillar[2] * 0.45};  // dark, absorbs IR
    }
    o.columns.push_back(col);
  }
  if (c.plant_pot) {
    const auto p = place(0.25, kPillarClearanceM, "layout.plant_pot", false);
    o.columns.push_back({ColumnKind::kPot, p[0], p[1], 0.25, 0.5, pot, true, true});
  }
  for (int k = 0; k < c.objects; ++k) {
    const auto p = place(c.object_radius_m, kObjectClearanceM, "layout.objects", true);
    o.objects.push_back({ColumnKind::kObject, p[0], p[1], c.object_radius_m, c.object_height_m,
                         object, false, false});
  }
  return o;
}

}  // namespace pursuit::sim
