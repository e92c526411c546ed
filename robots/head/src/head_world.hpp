#pragma once
// The head world's physics in ODE (no rendering): a camera body on a vertical hinge (the verge
// axis, through the origin) driven by a velocity servo with hard stops, and optionally a pendulum
// bob hanging from a hinge whose axis is +z, swinging in the plane z = pendulum.distance_m.
// Gravity is -9.81 m/s^2 along y.

#include <array>
#include <optional>

#include "pursuit/sim/ode_handles.hpp"
#include "pursuit/robots/head/head_config.hpp"

namespace pursuit::sim {

using Vec3 = std::array<double, 3>;

class HeadWorld {
 public:
  // `pendulum_release_rad`: the string's angle from vertical at release (from rest; positive
  // puts the bob towards +x), or nullopt for a world without a pendulum.
  HeadWorld(const HeadScenarioConfig& config, std::optional<double> pendulum_release_rad);

  // One control step: physics_substeps ODE steps, the servo tracking `command` (rad/s, already
  // clipped to +-max_velocity) through the slow zone and the acceleration ramp.
  void StepControl(double command);

  double JointAngle() const;      // dJointGetHingeAngle, positive turns the camera towards +x
  double JointRate() const;       // measured hinge rate, rad/s
  double ServoVelocity() const { return servo_velocity_; }  // ramped motor target, rad/s
  Vec3 CameraForward() const;     // the camera body's +z axis in the world frame
  std::optional<Vec3> PendulumPosition() const;
  double Time() const { return time_s_; }
  double SubstepDt() const { return dt_; }

 private:
  HeadJointConfig joint_;
  int substeps_;
  double dt_;
  double servo_velocity_ = 0.0;
  double time_s_ = 0.0;
  // Owners in creation order: destroyed in reverse, joints first, world last.
  ode::World world_;
  ode::Body camera_;
  ode::Body bob_;
  ode::Joint verge_;
  ode::Joint string_;
};

}  // namespace pursuit::sim
