#pragma once
// The synchro-drive base in ODE: one body held to the floor plane by a Plane2D joint (it can
// only translate in x, y and turn about z), driven by a linear motor along its own x axis (the
// wheels' rolling direction, force-limited), a second one across it holding the sideways speed
// at 0 (the wheels do not slide sideways), and the Plane2D angular motor for rotation. The
// commanded velocities (T, R) are approached under the acceleration limits; walls, pillars and
// the pot stop the body through contacts, so the encoders, which measure the body's velocity,
// read t near 0 while the robot pushes into a wall.
//
// The body's collision shape is a sphere of the base's radius, its centre 0.3 m up: ODE 0.16
// without libccd has no cylinder-cylinder contacts, and sphere-box and sphere-cylinder cover every
// obstacle (mobile_world_test drives into each kind). The infra-red ring is a set of ODE rays.

#include <vector>

#include "mobile_camera.hpp"
#include "office.hpp"
#include "pursuit/robots/mobile/mobile_config.hpp"
#include "pursuit/sim/ode_handles.hpp"

namespace pursuit::sim {

class MobileWorld {
 public:
  MobileWorld(const Office& office, const MobileDriveConfig& drive, const IrRingConfig& ir,
              const MobilePose& start);

  // One physics step of `dt` towards the commanded velocities (already clipped).
  void Substep(double dt, double translation_mps, double rotation_radps);

  MobilePose Pose() const;
  double MeasuredTranslation() const;  // encoder t: the body's velocity along its heading, m/s
  double MeasuredRotation() const;     // encoder r, rad/s
  // Touching an obstacle after the last Substep.
  bool InContact() const { return in_contact_; }
  // Range of each infra-red beam beyond the body's surface, m (range_m when nothing is seen).
  // Beam k points at k * 360 / beams degrees from the heading, counter-clockwise.
  std::vector<double> InfraRed() const;

 private:
  const Office& office_;
  MobileDriveConfig drive_;
  IrRingConfig ir_;
  ode::World world_;
  ode::Space space_;
  ode::JointGroup contacts_;
  ode::Body body_;
  ode::Geom shape_;
  ode::Joint plane_;
  ode::Joint motor_;
  std::vector<ode::Geom> obstacles_;       // every colliding obstacle
  std::vector<bool> obstacle_ir_visible_;  // per obstacle
  mutable ode::Geom ray_;
  double reference_t_ = 0.0;
  double reference_r_ = 0.0;
  bool in_contact_ = false;
};

}  // namespace pursuit::sim
