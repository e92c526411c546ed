// Wheel model: each link is one box whose ground contacts have ODE's two-direction friction
// pyramid, friction direction 1 along the link's x axis with coefficient friction_along (the
// passive wheels roll) and direction 2 across it with friction_across (they do not slide), both
// proportional to the normal force (dContactApprox1). seeds/README.md checked this stand-in;
// with Table 3.1's gait, link mass 1 kg and servo gain 20/s it gives 1.93-2.02 m/s after the
// smoothing ramp (snake_env_test: GaitSpeed, 3 seeds). While tuning (before the solver seed was
// fixed, so single noisy runs): 2 kg links saturate the 20 N m servos (1.2 m/s), gain 30/s made
// about 1.7 m/s with twice the head swing. Real wheels were not built or measured: 18 more
// bodies and hinges would add constraint rows (ODE's cost grows with them) for the effect this
// stand-in already gives.
#include "snake_world.hpp"

#include <algorithm>
#include <cmath>

namespace pursuit::sim {

namespace {
constexpr double kGravity = 9.81;
constexpr int kMaxContactsPerLink = 4;
constexpr double kContactSoftErp = 0.5;
constexpr double kContactSoftCfm = 1e-4;
constexpr double kStopErp = 0.8;
}  // namespace

SnakeWorld::SnakeWorld(const SnakeRobotConfig& config, unsigned long solver_seed)
    : config_(config),
      world_(ode::MakeWorld()),
      space_(ode::MakeSimpleSpace()),
      ground_(dCreatePlane(space_.get(), 0.0, 0.0, 1.0, 0.0)),
      contacts_(ode::MakeJointGroup()) {
  dWorldSetGravity(world_.get(), 0.0, 0.0, -kGravity);
  dWorldSetQuickStepNumIterations(world_.get(), config_.quickstep_iterations);
  dWorldSetAutoDisableFlag(world_.get(), 0);

  const double length = config_.link_length_m;
  const double z = config_.link_height_m / 2.0;
  for (int k = 0; k < config_.links; ++k) {
    ode::Body body = ode::MakeBody(world_.get());
    dMass mass;
    dMassSetBoxTotal(&mass, config_.link_mass_kg, length, config_.link_width_m,
                     config_.link_height_m);
    dBodySetMass(body.get(), &mass);
    dBodySetPosition(body.get(), -k * length, 0.0, z);
    ode::Geom geom(
        dCreateBox(space_.get(), length, config_.link_width_m, config_.link_height_m));
    dGeomSetBody(geom.get(), body.get());
    links_.push_back(std::move(body));
    geoms_.push_back(std::move(geom));
  }
  for (int k = 0; k + 1 < config_.links; ++k) {
    ode::Joint hinge = ode::MakeHinge(world_.get());
    // body1 = head side, body2 = tail side: the angle is the head side's yaw relative to the
    // tail side, counter-clockwise positive about +z.
    dJointAttach(hinge.get(), links_[k].get(), links_[k + 1].get());
    dJointSetHingeAnchor(hinge.get(), -(k + 0.5) * length, 0.0, z);
    dJointSetHingeAxis(hinge.get(), 0.0, 0.0, 1.0);
    dJointSetHingeParam(hinge.get(), dParamFMax, config_.servo_max_force);
    dJointSetHingeParam(hinge.get(), dParamVel, 0.0);
    dJointSetHingeParam(hinge.get(), dParamLoStop, -config_.joint_limit_rad);
    dJointSetHingeParam(hinge.get(), dParamHiStop, config_.joint_limit_rad);
    dJointSetHingeParam(hinge.get(), dParamStopERP, kStopErp);
    dJointSetHingeParam(hinge.get(), dParamBounce, 0.0);
    joints_.push_back(std::move(hinge));
  }
  contact_buffer_.resize(kMaxContactsPerLink);
  solver_seed_ = solver_seed;
}

void SnakeWorld::Substep(std::span<const double> targets) {
  for (size_t k = 0; k < joints_.size(); ++k) {
    dJointID hinge = joints_[k].get();
    const double error = targets[k] - dJointGetHingeAngle(hinge);
    const double velocity = std::clamp(config_.servo_gain * error, -config_.servo_max_velocity,
                                       config_.servo_max_velocity);
    dJointSetHingeParam(hinge, dParamVel, velocity);
    // As in head_world.cpp: ODE cannot power a joint off an active stop, so the stop the servo
    // moves away from is lifted while it does.
    dJointSetHingeParam(hinge, dParamLoStop,
                        velocity > 0.0 ? -dInfinity : -config_.joint_limit_rad);
    dJointSetHingeParam(hinge, dParamHiStop, velocity < 0.0 ? dInfinity : config_.joint_limit_rad);
  }

  // Ground contacts only: the links never touch each other in a planar gait within +-90 deg
  // except at their shared joint corners, which the hinge already constrains.
  dContactGeom* geom_buffer = &contact_buffer_[0].geom;
  for (size_t k = 0; k < geoms_.size(); ++k) {
    const int n = dCollide(geoms_[k].get(), ground_.get(), kMaxContactsPerLink, geom_buffer,
                           sizeof(dContact));
    const dReal* r = dBodyGetRotation(links_[k].get());
    // The link's x axis projected on the ground: the wheels' rolling direction.
    double ax = r[0];
    double ay = r[4];
    const double norm = std::hypot(ax, ay);
    if (norm > 1e-9) {
      ax /= norm;
      ay /= norm;
    } else {
      ax = 1.0;
      ay = 0.0;
    }
    for (int c = 0; c < n; ++c) {
      dContact& contact = contact_buffer_[c];
      contact.surface.mode = dContactMu2 | dContactFDir1 | dContactApprox1 | dContactSoftERP |
                             dContactSoftCFM;
      contact.surface.mu = config_.friction_along;
      contact.surface.mu2 = config_.friction_across;
      contact.surface.soft_erp = kContactSoftErp;
      contact.surface.soft_cfm = kContactSoftCfm;
      contact.fdir1[0] = ax;
      contact.fdir1[1] = ay;
      contact.fdir1[2] = 0.0;
      contact.fdir1[3] = 0.0;
      dJointID joint = dJointCreateContact(world_.get(), contacts_.get(), &contact);
      dJointAttach(joint, links_[k].get(), nullptr);
    }
  }
  // QuickStep shuffles its constraints with ODE's process-global random generator (dRandInt),
  // which makes the gait's outcome depend on whatever else used it. Each world keeps its own
  // generator state and swaps it in around the step, so an episode is a function of its seed.
  // (Worlds stepped concurrently on several threads would still race on that global.)
  dRandSetSeed(solver_seed_);
  dWorldQuickStep(world_.get(), config_.physics_dt_s);
  solver_seed_ = dRandGetSeed();
  dJointGroupEmpty(contacts_.get());
  time_s_ += config_.physics_dt_s;
}

double SnakeWorld::JointAngle(int joint) const {
  return dJointGetHingeAngle(joints_[static_cast<size_t>(joint)].get());
}

SnakePose SnakeWorld::LinkPose(int link) const {
  dBodyID body = links_[static_cast<size_t>(link)].get();
  const dReal* p = dBodyGetPosition(body);
  const dReal* r = dBodyGetRotation(body);  // 3x4 row-major
  SnakePose pose;
  pose.position = {p[0], p[1], p[2]};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) pose.rotation[row * 3 + col] = r[row * 4 + col];
  }
  return pose;
}

std::array<double, 2> SnakeWorld::LinkXY(int link) const {
  const dReal* p = dBodyGetPosition(links_[static_cast<size_t>(link)].get());
  return {p[0], p[1]};
}

std::array<double, 2> SnakeWorld::HeadVelocityXY() const {
  const dReal* v = dBodyGetLinearVel(links_[0].get());
  return {v[0], v[1]};
}

double SnakeWorld::HeadYaw() const {
  const dReal* r = dBodyGetRotation(links_[0].get());
  return std::atan2(r[4], r[0]);
}

}  // namespace pursuit::sim
