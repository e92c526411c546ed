#include "pursuit/robots/head/head_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pursuit::eval {
namespace {

constexpr double kDt = 1.0 / 15.0;

// A perfectly tracked trace of n steps with a static, centred target.
HeadTrace StaticTrace(size_t n) {
  HeadTrace t;
  t.dt = kDt;
  t.x_px.assign(n, 0.0);
  t.dx_pxps.assign(n, 0.0);
  t.visible.assign(n, 1);
  t.joint_angle.assign(n, 0.0);
  t.joint_velocity.assign(n, 0.0);
  t.action.assign(n, 0.0);
  t.target_bearing.assign(n, 0.0);
  t.true_x_px.assign(n, 0.0);
  t.in_view.assign(n, 1);
  return t;
}

TEST(HeadMetrics, BiasAndStdOverVisibleSteps) {
  HeadTrace t = StaticTrace(5);
  t.x_px = {1.0, 2.0, 3.0, 4.0, 100.0};
  t.dx_pxps = {-2.0, 2.0, -2.0, 2.0, 500.0};
  t.true_x_px = t.x_px;
  t.visible[4] = 0;
  const HeadMetrics m = ComputeHeadMetrics(t);
  EXPECT_EQ(m.steps, 5);
  EXPECT_DOUBLE_EQ(m.position_bias_px, 2.5);
  EXPECT_DOUBLE_EQ(m.position_std_px, std::sqrt(1.25));  // population std
  EXPECT_DOUBLE_EQ(m.velocity_bias_pxps, 0.0);
  EXPECT_DOUBLE_EQ(m.velocity_std_pxps, 2.0);
  EXPECT_FALSE(m.success);  // step 4 not visible
}

TEST(HeadMetrics, SuccessNeedsEveryStepInViewVisibleAndAccurate) {
  HeadTrace t = StaticTrace(20);
  for (size_t i = 0; i < 20; ++i) {
    t.true_x_px[i] = 0.5 * static_cast<double>(i);
    t.x_px[i] = t.true_x_px[i] + 9.9;
  }
  EXPECT_TRUE(ComputeHeadMetrics(t).success);

  HeadTrace off = t;
  off.x_px[7] = off.true_x_px[7] + 10.5;
  EXPECT_FALSE(ComputeHeadMetrics(off).success);
  HeadMetricOptions loose;
  loose.track_tolerance_px = 11.0;
  EXPECT_TRUE(ComputeHeadMetrics(off, loose).success);

  HeadTrace hidden = t;
  hidden.visible[19] = 0;
  EXPECT_FALSE(ComputeHeadMetrics(hidden).success);

  HeadTrace out_of_view = t;
  out_of_view.in_view[0] = 0;
  EXPECT_FALSE(ComputeHeadMetrics(out_of_view).success);

  EXPECT_FALSE(ComputeHeadMetrics(HeadTrace{}).success);  // no steps
}

TEST(HeadMetrics, StaticTargetHasNoLagAndNoJumps) {
  const HeadMetrics m = ComputeHeadMetrics(StaticTrace(50));
  EXPECT_TRUE(m.success);
  EXPECT_TRUE(std::isnan(m.lag_s));
  EXPECT_TRUE(std::isnan(m.settle_s));
  EXPECT_TRUE(std::isnan(m.overshoot_px));
}

TEST(HeadMetrics, LagOfSwingingTarget) {
  HeadTrace t = StaticTrace(300);
  for (size_t i = 0; i < 300; ++i) {
    const double time = static_cast<double>(i) * kDt;
    // Peak bearing change 0.15 * 2 pi * 0.4 / 15 = 0.025 rad per step: below the jump threshold.
    t.target_bearing[i] = 0.15 * std::sin(2.0 * std::numbers::pi * 0.4 * time);
    t.joint_angle[i] = 0.15 * std::sin(2.0 * std::numbers::pi * 0.4 * (time - 0.2));
  }
  const HeadMetrics m = ComputeHeadMetrics(t);
  EXPECT_NEAR(m.lag_s, 0.2, 0.01);
  EXPECT_TRUE(std::isnan(m.settle_s));  // a smooth swing has no jumps
  EXPECT_TRUE(std::isnan(m.overshoot_px));
}

// Two jumps with hand-made error responses.
HeadTrace StepResponse() {
  HeadTrace t = StaticTrace(50);
  for (size_t i = 10; i < 30; ++i) t.target_bearing[i] = 0.25;
  for (size_t i = 30; i < 50; ++i) t.target_bearing[i] = 0.0;
  // Jump 1 at step 10: 40, 20, 5, -6 (overshoot 6), then -2, 1, 0.5 settle from step 14.
  const double r1[] = {40.0, 20.0, 5.0, -6.0, -2.0, 1.0, 0.5};
  for (size_t i = 0; i < 7; ++i) t.x_px[10 + i] = r1[i];
  // Jump 2 at step 30: -30, -10, -3, -1, 0: settles from step 32, never crosses zero.
  const double r2[] = {-30.0, -10.0, -3.0, -1.0, 0.0};
  for (size_t i = 0; i < 5; ++i) t.x_px[30 + i] = r2[i];
  t.true_x_px = t.x_px;
  for (size_t i = 3; i < 50; ++i) t.joint_angle[i] = t.target_bearing[i - 3];  // camera follows
  return t;
}

TEST(HeadMetrics, SettleAndOvershootAfterJumps) {
  const HeadMetrics m = ComputeHeadMetrics(StepResponse());
  EXPECT_TRUE(m.success);
  EXPECT_NEAR(m.settle_s, (4.0 + 2.0) / 2.0 * kDt, 1e-12);
  EXPECT_NEAR(m.overshoot_px, (6.0 + 0.0) / 2.0, 1e-12);
  EXPECT_NEAR(m.lag_s, 3.0 * kDt, 0.01);  // jumping targets move: lag is computed for them too
}

TEST(HeadMetrics, SettleNeedsConsecutiveVisibleSteps) {
  HeadTrace t = StepResponse();
  t.visible[15] = 0;  // breaks the run 14, 15, 16: settles at 16 (16, 17, 18 are 0)
  const HeadMetrics m = ComputeHeadMetrics(t);
  EXPECT_NEAR(m.settle_s, (6.0 + 2.0) / 2.0 * kDt, 1e-12);

  HeadMetricOptions longer;
  longer.settle_hold_steps = 5;
  const HeadMetrics m5 = ComputeHeadMetrics(StepResponse(), longer);
  EXPECT_NEAR(m5.settle_s, (4.0 + 2.0) / 2.0 * kDt, 1e-12);
}

TEST(HeadMetrics, NeverSettlingCountsTheWholeSegment) {
  HeadTrace t = StepResponse();
  for (size_t i = 30; i < 50; ++i) t.x_px[i] = -30.0 + ((i % 2 != 0) ? 25.0 : 0.0);  // -30/-5
  t.true_x_px = t.x_px;
  const HeadMetrics m = ComputeHeadMetrics(t);
  EXPECT_NEAR(m.settle_s, (4.0 + 20.0) / 2.0 * kDt, 1e-12);
}

TEST(HeadMetrics, MismatchedLengthsAreRejected) {
  HeadTrace t = StaticTrace(10);
  t.true_x_px.resize(9);
  EXPECT_THROW(ComputeHeadMetrics(t), std::invalid_argument);
}

TEST(HeadMetrics, NothingVisibleGivesNaNStatistics) {
  HeadTrace t = StaticTrace(10);
  t.visible.assign(10, 0);
  const HeadMetrics m = ComputeHeadMetrics(t);
  EXPECT_FALSE(m.success);
  EXPECT_TRUE(std::isnan(m.position_bias_px));
  EXPECT_TRUE(std::isnan(m.velocity_std_pxps));
}

}  // namespace
}  // namespace pursuit::eval
