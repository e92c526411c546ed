#include "mobile_world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pursuit::sim {

namespace {
constexpr double kShapeHeightM = 0.3;  // the sphere's centre above the floor
constexpr int kMaxContacts = 4;
constexpr double kWallFriction = 0.3;  // the bumper slides along a wall
constexpr double kContactErp = 0.5;
constexpr double kContactCfm = 1e-5;
constexpr double kSidewaysForceN = 5000.0;  // wheels' grip across their rolling direction

double Approach(double value, double target, double max_step) {
  return value + std::clamp(target - value, -max_step, max_step);
}
}  // namespace

MobileWorld::MobileWorld(const Office& office, const MobileDriveConfig& drive,
                         const IrRingConfig& ir, const MobilePose& start)
    : office_(office),
      drive_(drive),
      ir_(ir),
      world_(ode::MakeWorld()),
      space_(ode::MakeSimpleSpace()),
      contacts_(ode::MakeJointGroup()),
      body_(ode::MakeBody(world_.get())) {
  dWorldSetGravity(world_.get(), 0.0, 0.0, 0.0);  // the Plane2D joint carries the weight
  dWorldSetAutoDisableFlag(world_.get(), 0);
  dMass mass;
  dMassSetCylinderTotal(&mass, drive_.mass_kg, 3, drive_.radius_m, 0.8);
  dBodySetMass(body_.get(), &mass);
  dBodySetPosition(body_.get(), start.x, start.y, 0.0);
  dMatrix3 r;
  dRFromAxisAndAngle(r, 0.0, 0.0, 1.0, start.yaw);
  dBodySetRotation(body_.get(), r);

  shape_ = ode::Geom(dCreateSphere(nullptr, drive_.radius_m));
  dGeomSetBody(shape_.get(), body_.get());
  dGeomSetOffsetPosition(shape_.get(), 0.0, 0.0, kShapeHeightM);

  plane_ = ode::Joint(dJointCreatePlane2D(world_.get(), nullptr));
  dJointAttach(plane_.get(), body_.get(), nullptr);
  dJointSetPlane2DAngleParam(plane_.get(), dParamFMax, drive_.drive_torque_nm);
  motor_ = ode::Joint(dJointCreateLMotor(world_.get(), nullptr));
  dJointAttach(motor_.get(), body_.get(), nullptr);
  dJointSetLMotorNumAxes(motor_.get(), 2);
  // rel 1 anchors an axis to the body, but ODE takes it in world coordinates at this moment:
  // the body's x (rolling) and y (sideways) axes as they point now.
  const double cos_yaw = std::cos(start.yaw), sin_yaw = std::sin(start.yaw);
  dJointSetLMotorAxis(motor_.get(), 0, 1, cos_yaw, sin_yaw, 0.0);
  dJointSetLMotorAxis(motor_.get(), 1, 1, -sin_yaw, cos_yaw, 0.0);
  dJointSetLMotorParam(motor_.get(), dParamFMax, drive_.drive_force_n);
  dJointSetLMotorParam(motor_.get(), dParamFMax2, kSidewaysForceN);
  dJointSetLMotorParam(motor_.get(), dParamVel2, 0.0);

  for (const auto& w : office_.walls) {
    ode::Geom g(dCreateBox(nullptr, w.x1 - w.x0, w.y1 - w.y0, w.height));
    dGeomSetPosition(g.get(), (w.x0 + w.x1) / 2, (w.y0 + w.y1) / 2, w.height / 2);
    obstacles_.push_back(std::move(g));
    obstacle_ir_visible_.push_back(true);
  }
  for (const auto& c : office_.columns) {
    ode::Geom g(dCreateCylinder(nullptr, c.radius, c.height));  // axis along z
    dGeomSetPosition(g.get(), c.x, c.y, c.height / 2);
    obstacles_.push_back(std::move(g));
    obstacle_ir_visible_.push_back(c.ir_visible);
  }
  ray_ = ode::Geom(dCreateRay(nullptr, ir_.range_m));
}

void MobileWorld::Substep(double dt, double translation_mps, double rotation_radps) {
  reference_t_ = Approach(reference_t_, translation_mps, drive_.max_translation_accel * dt);
  reference_r_ = Approach(reference_r_, rotation_radps, drive_.max_rotation_accel * dt);
  dJointSetLMotorParam(motor_.get(), dParamVel, reference_t_);
  dJointSetPlane2DAngleParam(plane_.get(), dParamVel, reference_r_);

  in_contact_ = false;
  dContact contact[kMaxContacts];
  for (const auto& obstacle : obstacles_) {
    const int n = dCollide(shape_.get(), obstacle.get(), kMaxContacts, &contact[0].geom,
                           sizeof(dContact));
    for (int i = 0; i < n; ++i) {
      in_contact_ = true;
      contact[i].surface.mode = dContactSoftERP | dContactSoftCFM;
      contact[i].surface.mu = kWallFriction * drive_.mass_kg * 9.81;
      contact[i].surface.soft_erp = kContactErp;
      contact[i].surface.soft_cfm = kContactCfm;
      // The contact sits at the sphere's height; the body moves in the plane z = 0 only.
      contact[i].geom.normal[2] = 0.0;
      const double nn = std::hypot(contact[i].geom.normal[0], contact[i].geom.normal[1]);
      if (nn < 1e-9) continue;
      contact[i].geom.normal[0] /= nn;
      contact[i].geom.normal[1] /= nn;
      dJointID j = dJointCreateContact(world_.get(), contacts_.get(), &contact[i]);
      dJointAttach(j, body_.get(), nullptr);
    }
  }
  dWorldStep(world_.get(), dt);
  dJointGroupEmpty(contacts_.get());
}

MobilePose MobileWorld::Pose() const {
  const dReal* p = dBodyGetPosition(body_.get());
  const dReal* r = dBodyGetRotation(body_.get());
  return {p[0], p[1], std::atan2(r[4], r[0])};
}

double MobileWorld::MeasuredTranslation() const {
  const dReal* v = dBodyGetLinearVel(body_.get());
  const double yaw = Pose().yaw;
  return v[0] * std::cos(yaw) + v[1] * std::sin(yaw);
}

double MobileWorld::MeasuredRotation() const { return dBodyGetAngularVel(body_.get())[2]; }

std::vector<double> MobileWorld::InfraRed() const {
  const MobilePose pose = Pose();
  std::vector<double> ranges(static_cast<size_t>(ir_.beams), ir_.range_m);
  dContactGeom hit;
  for (int k = 0; k < ir_.beams; ++k) {
    const double a = pose.yaw + 2.0 * std::numbers::pi * k / ir_.beams;
    const double dx = std::cos(a), dy = std::sin(a);
    dGeomRaySet(ray_.get(), pose.x + drive_.radius_m * dx, pose.y + drive_.radius_m * dy,
                ir_.height_m, dx, dy, 0.0);
    for (size_t o = 0; o < obstacles_.size(); ++o) {
      if (!obstacle_ir_visible_[o]) continue;
      if (dCollide(ray_.get(), obstacles_[o].get(), 1, &hit, sizeof(dContactGeom)) > 0) {
        ranges[static_cast<size_t>(k)] = std::min(ranges[static_cast<size_t>(k)], hit.depth);
      }
    }
  }
  return ranges;
}

}  // namespace pursuit::sim
