// The synchro drive in ODE: acceleration-limited velocities, no sideways motion, the encoders
// reading near 0 against an obstacle, contacts with every obstacle shape (ODE 0.16 returns none
// for some shape pairs without libccd), and the infra-red ring seeing what it should.
#include "mobile_world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pursuit::sim {
namespace {

constexpr double kDt = 0.01;

// An empty 10 x 10 m room (outer walls only) with `columns` added.
Office Room(std::vector<Column> columns = {}) {
  Office o;
  o.width_m = 10;
  o.depth_m = 10;
  const Bgr grey{150, 150, 150};
  o.walls = {{-0.1, -0.1, 10.1, 0.0, 1.2, grey}, {-0.1, 10.0, 10.1, 10.1, 1.2, grey},
             {-0.1, 0.0, 0.0, 10.0, 1.2, grey},  {10.0, 0.0, 10.1, 10.0, 1.2, grey}};
  o.columns = std::move(columns);
  return o;
}

void Drive(MobileWorld& w, double seconds, double T, double R) {
  for (int i = 0; i < static_cast<int>(std::lround(seconds / kDt)); ++i) w.Substep(kDt, T, R);
}

TEST(MobileWorld, TranslationRampsAtTheAccelerationLimitAndHoldsTheCommand) {
  const Office office = Room();
  MobileDriveConfig drive;  // 0.4 m/s^2
  const double yaw = 2.0;  // any heading: the drive pushes along the body's own x axis
  MobileWorld w(office, drive, IrRingConfig{}, {5, 5, yaw});
  Drive(w, 0.5, 0.3, 0.0);
  EXPECT_NEAR(w.MeasuredTranslation(), 0.2, 0.01);  // 0.4 m/s^2 x 0.5 s
  Drive(w, 1.0, 0.3, 0.0);
  EXPECT_NEAR(w.MeasuredTranslation(), 0.3, 0.005);
  const double along = (w.Pose().x - 5) * std::cos(yaw) + (w.Pose().y - 5) * std::sin(yaw);
  const double across = -(w.Pose().x - 5) * std::sin(yaw) + (w.Pose().y - 5) * std::cos(yaw);
  EXPECT_NEAR(along, 0.5 * 0.4 * 0.75 * 0.75 + 0.3 * 0.75, 0.01);  // ramp to 0.3, then hold
  EXPECT_NEAR(across, 0.0, 1e-4);
  EXPECT_NEAR(w.Pose().yaw, yaw, 1e-6);
}

TEST(MobileWorld, RotationRampsAndTheBaseNeverSlidesSideways) {
  const Office office = Room();
  MobileDriveConfig drive;  // 1.2 rad/s^2
  MobileWorld w(office, drive, IrRingConfig{}, {5, 5, 0.3});
  Drive(w, 0.25, 0.0, 0.6);
  EXPECT_NEAR(w.MeasuredRotation(), 0.3, 0.02);
  // Driving an arc: the velocity stays along the heading (synchro drive).
  MobileWorld arc(office, drive, IrRingConfig{}, {5, 5, 0.0});
  double worst_sideways = 0.0;
  MobilePose last = arc.Pose();
  for (int i = 0; i < 300; ++i) {
    arc.Substep(kDt, 0.3, 0.5);
    const MobilePose p = arc.Pose();
    const double vx = (p.x - last.x) / kDt, vy = (p.y - last.y) / kDt;
    const double sideways = -std::sin(p.yaw) * vx + std::cos(p.yaw) * vy;
    if (i > 10) worst_sideways = std::max(worst_sideways, std::abs(sideways));
    last = p;
  }
  EXPECT_LT(worst_sideways, 0.02);
  EXPECT_GT(std::abs(arc.Pose().yaw), 0.5);  // it did turn
}

// Drives at `obstacle` along +x for 8 s; returns the robot's final x and encoder reading.
struct Crash {
  double x, t;
  bool contact;
};
Crash DriveInto(const Office& office, double start_x) {
  MobileWorld w(office, MobileDriveConfig{}, IrRingConfig{}, {start_x, 5, 0});
  Drive(w, 8.0, 0.4, 0.0);
  return {w.Pose().x, w.MeasuredTranslation(), w.InContact()};
}

TEST(MobileWorld, DrivingIntoAWallStopsTheRobotAndTheEncodersReadNearZero) {
  const Crash c = DriveInto(Room(), 7.0);
  EXPECT_TRUE(c.contact);
  EXPECT_NEAR(c.x, 10.0 - MobileDriveConfig{}.radius_m, 0.03);  // touching, not through
  EXPECT_LT(std::abs(c.t), 0.02);
}

TEST(MobileWorld, DrivingIntoAPillarAndIntoThePotMakesContactToo) {
  for (const Column& c : {Column{ColumnKind::kPillar, 7.0, 5.0, 0.15, 2.4, {}, true, true},
                          Column{ColumnKind::kPot, 7.0, 5.0, 0.25, 0.5, {}, true, true}}) {
    const Crash crash = DriveInto(Room({c}), 4.0);
    EXPECT_TRUE(crash.contact) << "radius " << c.radius;
    EXPECT_NEAR(crash.x, 7.0 - c.radius - MobileDriveConfig{}.radius_m, 0.03);
    EXPECT_LT(std::abs(crash.t), 0.02);
  }
}

TEST(MobileWorld, TheInfraRedRingSeesWallsAndPillarsButNotDarkOnes) {
  const IrRingConfig ir;  // 16 beams, 0.35 m
  const double r = MobileDriveConfig{}.radius_m;
  // A wall 0.2 m ahead of the body's surface (beam 0 looks along +x).
  MobileWorld near_wall(Room(), MobileDriveConfig{}, ir, {10.0 - r - 0.2, 5, 0});
  EXPECT_NEAR(near_wall.InfraRed()[0], 0.2, 1e-6);
  EXPECT_DOUBLE_EQ(near_wall.InfraRed()[8], ir.range_m);  // nothing behind
  Column pillar{ColumnKind::kPillar, 5.0 + r + 0.1 + 0.15, 5.0, 0.15, 2.4, {}, true, true};
  MobileWorld sees(Room({pillar}), MobileDriveConfig{}, ir, {5, 5, 0});
  EXPECT_NEAR(sees.InfraRed()[0], 0.1, 1e-6);
  pillar.ir_visible = false;
  MobileWorld blind(Room({pillar}), MobileDriveConfig{}, ir, {5, 5, 0});
  EXPECT_DOUBLE_EQ(blind.InfraRed()[0], ir.range_m);
}

}  // namespace
}  // namespace pursuit::sim
