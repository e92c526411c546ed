#pragma once
// The snake's physics in ODE (no rendering, no gait): `links` boxes in a row on the plane z = 0,
// joined by yaw hinges with velocity-servo position control, anisotropic contact friction for the
// passive wheels, QuickStep. Frame and joint conventions: snake_config.hpp.

#include <array>
#include <span>
#include <vector>

#include "pursuit/robots/snake/snake_config.hpp"
#include "pursuit/sim/ode_handles.hpp"

namespace pursuit::sim {

struct SnakePose {
  std::array<double, 3> position{};  // world, m
  std::array<double, 9> rotation{};  // row-major 3x3, columns are the body's x, y, z axes
};

class SnakeWorld {
 public:
  // `solver_seed` seeds ODE's random constraint ordering in QuickStep (see Substep).
  explicit SnakeWorld(const SnakeRobotConfig& config, unsigned long solver_seed = 0);

  // One physics step of physics_dt_s towards `targets` (rad, one per joint, already clipped).
  void Substep(std::span<const double> targets);

  int Links() const { return static_cast<int>(links_.size()); }
  int Joints() const { return static_cast<int>(joints_.size()); }
  double JointAngle(int joint) const;
  SnakePose LinkPose(int link) const;
  SnakePose HeadPose() const { return LinkPose(0); }
  std::array<double, 2> HeadXY() const { return LinkXY(0); }
  // Centre of link `link` (0 = head) on the ground plane, world frame, m.
  std::array<double, 2> LinkXY(int link) const;
  std::array<double, 2> HeadVelocityXY() const;
  double HeadYaw() const;
  double Time() const { return time_s_; }

 private:
  SnakeRobotConfig config_;
  // Declaration order = creation order; destroyed in reverse (joints and geoms before bodies,
  // bodies before the world).
  ode::World world_;
  ode::Space space_;
  ode::Geom ground_;
  ode::JointGroup contacts_;
  std::vector<ode::Body> links_;
  std::vector<ode::Geom> geoms_;
  std::vector<ode::Joint> joints_;
  std::vector<dContact> contact_buffer_;
  double time_s_ = 0.0;
  unsigned long solver_seed_;
};

}  // namespace pursuit::sim
