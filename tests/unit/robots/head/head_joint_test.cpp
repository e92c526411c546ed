// The verge joint: velocity limit, acceleration ramp, slow zone, hard stops, sign convention.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "head_servo.hpp"
#include "head_world.hpp"
#include "pursuit/robots/head/head_env.hpp"
#include "../sim_test_util.hpp"
#include "quiet_static.hpp"

namespace pursuit::sim {
namespace {

using testing::Step;
using testing::Truth;

using testing::QuietStatic;

double Angle(const Env& env) { return Truth(env, "joint_angle_rad"); }

TEST(HeadServo, SlowZoneCeiling) {
  const HeadJointConfig j;  // +-0.7 rad stops, 0.15 rad zone, 2 rad/s
  EXPECT_DOUBLE_EQ(SlowZoneCeiling(0.0, 1.0, j), 2.0);
  EXPECT_DOUBLE_EQ(SlowZoneCeiling(0.55, 1.0, j), 2.0);            // edge of the zone
  EXPECT_NEAR(SlowZoneCeiling(0.625, 1.0, j), 2.0 * 0.6, 1e-12);    // halfway: 60%
  EXPECT_NEAR(SlowZoneCeiling(0.7, 1.0, j), 0.4, 1e-12);           // at the stop: 20%
  EXPECT_NEAR(SlowZoneCeiling(-0.7, -1.0, j), 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(SlowZoneCeiling(0.69, -1.0, j), 2.0);           // moving away: not slowed
  EXPECT_DOUBLE_EQ(SlowZoneCeiling(-0.69, 1.0, j), 2.0);
  EXPECT_NEAR(LimitBySlowZone(-5.0, -0.7, j), -0.4, 1e-12);
  EXPECT_DOUBLE_EQ(ClipVelocityCommand(-7.0, j), -2.0);
  EXPECT_DOUBLE_EQ(RampToward(0.0, 1.0, 0.125), 0.125);
  EXPECT_DOUBLE_EQ(RampToward(1.0, 0.9, 0.125), 0.9);
}

TEST(HeadJoint, VelocityIsClippedToTheLimit) {
  HeadScenarioConfig c = QuietStatic();
  c.joint.lower_limit = -3.0;
  c.joint.upper_limit = 3.0;
  HeadEnv env(c);
  const double period = env.ControlPeriod();
  double previous = Angle(env);
  for (int k = 0; k < 10; ++k) {
    Step(env, 10.0);
    EXPECT_DOUBLE_EQ(env.Reading().proprioception[1], 2.0);  // the clipped command
    const double rate = (Angle(env) - previous) / period;
    previous = Angle(env);
    EXPECT_LE(rate, 2.0 + 1e-6);
    if (k >= 2) {
      EXPECT_NEAR(rate, 2.0, 1e-3) << "step " << k;  // ramp done after 2/15 s
    }
  }
}

TEST(HeadJoint, AccelerationIsRamped) {
  HeadEnv env(QuietStatic());
  // 8 substeps of 1/120 s at 15 rad/s^2: the servo velocity climbs by 0.125 rad/s per substep.
  const double dt = 1.0 / 120.0;
  Step(env, 2.0);
  EXPECT_NEAR(Angle(env), 15.0 * dt * dt * 36.0, 5e-4);  // sum of k*a*dt*dt, k = 1..8
  Step(env, 2.0);
  EXPECT_NEAR(Angle(env), 15.0 * dt * dt * 36.0 + dt * (8.0 + 4.5), 1e-3);
  // Reversing is ramped too: one step later the joint is still moving forward.
  const double before = Angle(env);
  Step(env, -2.0);
  EXPECT_GT(Angle(env), before);
}

TEST(HeadJoint, HardStopsHold) {
  HeadScenarioConfig c = QuietStatic();
  c.joint.slow_zone = 0.0;  // hit the stop at full speed
  HeadEnv env(c);
  const double max_move = 2.0 * env.ControlPeriod() + 1e-6;
  double highest = -1.0;
  double previous = 0.0;
  for (int k = 0; k < 30; ++k) {
    Step(env, 2.0);
    highest = std::max(highest, Angle(env));
    EXPECT_LE(std::abs(Angle(env) - previous), max_move);
    previous = Angle(env);
  }
  EXPECT_LE(highest, 0.7 + 0.02);
  EXPECT_NEAR(Angle(env), 0.7, 0.005);
  // Leaving the stop (the servo still pushing into it at first) never jumps.
  double lowest = 1.0;
  for (int k = 0; k < 40; ++k) {
    Step(env, -2.0);
    lowest = std::min(lowest, Angle(env));
    EXPECT_LE(std::abs(Angle(env) - previous), max_move) << "step " << k;
    previous = Angle(env);
  }
  EXPECT_GE(lowest, -0.7 - 0.02);
  EXPECT_NEAR(Angle(env), -0.7, 0.005);
}

// Servo at 120 Hz, one ODE step per call: the measured joint rate on the last step before the
// joint reaches the upper stop, and the number of steps to get there from rest at 0.
struct Approach {
  int steps = 0;
  double arrival_rate = 0.0;
};
Approach ApproachUpperStop(HeadJointConfig joint) {
  HeadScenarioConfig c = QuietStatic();
  c.joint = joint;
  c.control_hz = 120.0;
  c.physics_substeps = 1;
  HeadWorld world(c, std::nullopt);
  Approach a;
  while (world.JointAngle() < joint.upper_limit - 1e-3 && a.steps < 1000) {
    a.arrival_rate = world.JointRate();
    world.StepControl(joint.max_velocity);
    ++a.steps;
  }
  return a;
}

TEST(HeadJoint, SlowZoneSlowsTheApproachToAStopOnly) {
  HeadJointConfig no_zone;
  no_zone.slow_zone = 0.0;
  const Approach without = ApproachUpperStop(no_zone);
  const Approach with = ApproachUpperStop(HeadJointConfig{});
  std::printf("arrival at the stop: %.3f rad/s without the slow zone, %.3f with (%d vs %d "
              "steps of 1/120 s)\n",
              without.arrival_rate, with.arrival_rate, without.steps, with.steps);
  EXPECT_NEAR(without.arrival_rate, 2.0, 1e-3);  // hits the stop at full speed
  EXPECT_LT(with.arrival_rate, 0.6);             // 20% of 2 rad/s at the stop, plus ramp lag
  EXPECT_GT(with.arrival_rate, 0.39);
  EXPECT_GT(with.steps, without.steps);
  // Leaving the stop is not slowed: from rest, two control steps of -2 rad/s are the pure ramp.
  HeadEnv env(QuietStatic());
  for (int k = 0; k < 20; ++k) Step(env, 2.0);
  for (int k = 0; k < 10; ++k) Step(env, 0.0);
  const double start = Angle(env);
  ASSERT_NEAR(start, 0.7, 1e-3);
  Step(env, -2.0);
  Step(env, -2.0);
  const double dt = 1.0 / 120.0;
  EXPECT_NEAR(start - Angle(env), 15.0 * dt * dt * 36.0 + dt * (8.0 + 4.5), 2e-3);
}

TEST(HeadJoint, PositiveCommandTurnsTheCameraTowardsPlusX) {
  HeadScenarioConfig c = QuietStatic();
  HeadWorld world(c, std::nullopt);
  for (int k = 0; k < 4; ++k) world.StepControl(1.0);
  const double angle = world.JointAngle();
  EXPECT_GT(angle, 0.1);
  EXPECT_GT(world.JointRate(), 0.0);
  const Vec3 forward = world.CameraForward();
  EXPECT_NEAR(forward[0], std::sin(angle), 1e-6);
  EXPECT_NEAR(forward[1], 0.0, 1e-6);
  EXPECT_NEAR(forward[2], std::cos(angle), 1e-6);
}

TEST(HeadJoint, TargetToTheRightHasPositivePixelError) {
  HeadScenarioConfig c = QuietStatic();
  c.hand.bearings_deg = {10.0};
  HeadEnv env(c);
  const double f = env.FocalLengthPx();
  EXPECT_NEAR(Truth(env, "target_x_px"), f * std::tan(10.0 * M_PI / 180.0), 1e-9);
  EXPECT_NEAR(Truth(env, "target_bearing_rad"), 10.0 * M_PI / 180.0, 1e-12);
  const double before = Truth(env, "target_x_px");
  Step(env, 1.0);  // turning towards the target brings it towards the centre
  EXPECT_LT(Truth(env, "target_x_px"), before);
  EXPECT_GT(Truth(env, "target_x_px"), 0.0);
  EXPECT_NEAR(Truth(env, "target_x_px"),
              f * std::tan(Truth(env, "target_bearing_rad") - Angle(env)), 1e-9);
}

}  // namespace
}  // namespace pursuit::sim
