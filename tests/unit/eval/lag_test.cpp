#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "pursuit/eval/lag.hpp"

namespace pursuit::eval {
namespace {

constexpr double kDt = 1.0 / 15.0;

std::vector<double> Sine(int n, double delay_s, double freq_hz = 0.4, double amp = 0.3,
                         double offset = 0.0) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) {
    v[i] = offset + amp * std::sin(2.0 * std::numbers::pi * freq_hz * (i * kDt - delay_s));
  }
  return v;
}

TEST(EstimateLag, RecoversWholeStepDelay) {
  const auto leader = Sine(300, 0.0);
  const auto follower = Sine(300, 0.2, 0.4, 0.25, 0.05);  // different gain and offset
  EXPECT_NEAR(EstimateLagSeconds(leader, follower, kDt, 1.0), 0.2, 0.01);
}

TEST(EstimateLag, RecoversSubStepDelays) {
  for (double delay : {0.1, 0.13, 0.25, 0.41, 0.03}) {
    const auto leader = Sine(300, 0.0);
    const auto follower = Sine(300, delay);
    EXPECT_NEAR(EstimateLagSeconds(leader, follower, kDt, 1.0), delay, 0.01) << delay;
  }
}

TEST(EstimateLag, NoDelayAndLeadingFollowerClampToZero) {
  const auto leader = Sine(300, 0.0);
  EXPECT_NEAR(EstimateLagSeconds(leader, leader, kDt, 1.0), 0.0, 1e-9);
  // The follower is ahead: the lag is clamped at 0.
  const auto ahead = Sine(300, -0.3);
  EXPECT_EQ(EstimateLagSeconds(leader, ahead, kDt, 1.0), 0.0);
}

TEST(EstimateLag, ConstantOrDegenerateIsNaN) {
  const auto moving = Sine(100, 0.0);
  const std::vector<double> constant(100, 0.7);
  EXPECT_TRUE(std::isnan(EstimateLagSeconds(constant, moving, kDt, 1.0)));
  EXPECT_TRUE(std::isnan(EstimateLagSeconds(moving, constant, kDt, 1.0)));
  EXPECT_TRUE(std::isnan(EstimateLagSeconds({}, {}, kDt, 1.0)));
  std::vector<double> with_nan = moving;
  with_nan[10] = std::nan("");
  EXPECT_TRUE(std::isnan(EstimateLagSeconds(with_nan, moving, kDt, 1.0)));
}

TEST(EstimateLag, SearchRangeLimitsTheAnswer) {
  const auto leader = Sine(300, 0.0);
  const auto follower = Sine(300, 0.6);
  EXPECT_NEAR(EstimateLagSeconds(leader, follower, kDt, 1.0), 0.6, 0.01);
  const double limited = EstimateLagSeconds(leader, follower, kDt, 0.3);
  EXPECT_LE(limited, 0.3 + 1e-12);
  EXPECT_GE(limited, 0.0);
}

TEST(EstimateLag, StepSignalLag) {
  // A jumping (static-target) bearing followed 4 steps later by a smoothed camera angle.
  std::vector<double> bearing(120, 0.0);
  std::vector<double> camera(120, 0.0);
  for (int i = 30; i < 120; ++i) bearing[i] = i < 75 ? 0.2 : -0.1;
  for (int i = 4; i < 120; ++i) camera[i] = bearing[i - 4];
  EXPECT_NEAR(EstimateLagSeconds(bearing, camera, kDt, 1.0), 4 * kDt, 0.01);
}

}  // namespace
}  // namespace pursuit::eval
