#include "head_world.hpp"

#include <cmath>

#include "head_servo.hpp"

namespace pursuit::sim {

namespace {
constexpr double kGravity = 9.81;
// Camera and verge bracket: a small box, centre of mass on the axis (gravity makes no torque).
constexpr double kCameraMassKg = 0.3;
constexpr double kCameraSizeM[3] = {0.06, 0.05, 0.08};
constexpr double kBobMassKg = 0.2;
constexpr double kStopErp = 0.8;  // stiff mechanical stops
}  // namespace

HeadWorld::HeadWorld(const HeadScenarioConfig& config, std::optional<double> pendulum_release_rad)
    : joint_(config.joint),
      substeps_(config.physics_substeps),
      dt_(1.0 / (config.control_hz * config.physics_substeps)),
      world_(ode::MakeWorld()) {
  dWorldSetGravity(world_.get(), 0.0, -kGravity, 0.0);

  camera_ = ode::MakeBody(world_.get());
  dMass mass;
  dMassSetBoxTotal(&mass, kCameraMassKg, kCameraSizeM[0], kCameraSizeM[1], kCameraSizeM[2]);
  dBodySetMass(camera_.get(), &mass);
  dBodySetPosition(camera_.get(), 0.0, 0.0, 0.0);

  // Hinge to the static world (body2 = 0). ODE measures the angle and rate as body1's rotation
  // about the axis, right-handed: rotating +z about +y by a positive angle moves it towards +x,
  // which is the convention of head_config.hpp.
  verge_ = ode::MakeHinge(world_.get());
  dJointAttach(verge_.get(), camera_.get(), nullptr);
  dJointSetHingeAnchor(verge_.get(), 0.0, 0.0, 0.0);
  dJointSetHingeAxis(verge_.get(), 0.0, 1.0, 0.0);
  dJointSetHingeParam(verge_.get(), dParamFMax, joint_.max_torque);
  dJointSetHingeParam(verge_.get(), dParamVel, 0.0);
  dJointSetHingeParam(verge_.get(), dParamLoStop, joint_.lower_limit);
  dJointSetHingeParam(verge_.get(), dParamHiStop, joint_.upper_limit);
  dJointSetHingeParam(verge_.get(), dParamBounce, 0.0);
  dJointSetHingeParam(verge_.get(), dParamStopERP, kStopErp);

  if (pendulum_release_rad) {
    const PendulumConfig& p = config.pendulum;
    const double phi = *pendulum_release_rad;
    bob_ = ode::MakeBody(world_.get());
    dMassSetSphereTotal(&mass, kBobMassKg, config.target_radius_m);
    dBodySetMass(bob_.get(), &mass);
    dBodySetPosition(bob_.get(), p.anchor_x_m + p.length_m * std::sin(phi),
                     p.anchor_y_m - p.length_m * std::cos(phi), p.distance_m);
    // Damping on every step whatever the speed (threshold 0), so it acts like linear drag.
    dBodySetLinearDamping(bob_.get(), p.linear_damping);
    dBodySetLinearDampingThreshold(bob_.get(), 0.0);
    string_ = ode::MakeHinge(world_.get());
    dJointAttach(string_.get(), bob_.get(), nullptr);
    dJointSetHingeAnchor(string_.get(), p.anchor_x_m, p.anchor_y_m, p.distance_m);
    dJointSetHingeAxis(string_.get(), 0.0, 0.0, 1.0);
  }
}

void HeadWorld::StepControl(double command) {
  const double max_step = joint_.max_acceleration * dt_;
  for (int k = 0; k < substeps_; ++k) {
    const double target = LimitBySlowZone(command, JointAngle(), joint_);
    servo_velocity_ = RampToward(servo_velocity_, target, max_step);
    dJointSetHingeParam(verge_.get(), dParamVel, servo_velocity_);
    // A stop only resists motion into it. ODE cannot power a joint away from an active limit
    // (it fakes that with a direct fudge_factor*FMax torque, which on this light camera flips the
    // joint by about a radian in one step), so the stop the servo moves away from is lifted
    // while it does; the motor constraint then drives the joint off it at the servo velocity.
    dJointSetHingeParam(verge_.get(), dParamLoStop,
                        servo_velocity_ > 0.0 ? -dInfinity : joint_.lower_limit);
    dJointSetHingeParam(verge_.get(), dParamHiStop,
                        servo_velocity_ < 0.0 ? dInfinity : joint_.upper_limit);
    dWorldStep(world_.get(), dt_);
    time_s_ += dt_;
  }
}

double HeadWorld::JointAngle() const { return dJointGetHingeAngle(verge_.get()); }

double HeadWorld::JointRate() const { return dJointGetHingeAngleRate(verge_.get()); }

Vec3 HeadWorld::CameraForward() const {
  const dReal* r = dBodyGetRotation(camera_.get());  // 3x4 row-major; column 2 is the body's z
  return {r[2], r[6], r[10]};
}

std::optional<Vec3> HeadWorld::PendulumPosition() const {
  if (!bob_) return std::nullopt;
  const dReal* p = dBodyGetPosition(bob_.get());
  return Vec3{p[0], p[1], p[2]};
}

}  // namespace pursuit::sim
