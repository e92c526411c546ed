#include "pursuit/robots/head/probe.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pursuit::eval {
namespace {

TEST(Probe, PendulumModelRestoresTowardsTheMiddle) {
  EXPECT_DOUBLE_EQ(PendulumJointAcceleration(0.0, 1.6, 0.64), 0.0);
  // Small angles: -(g/l) beta.
  EXPECT_NEAR(PendulumJointAcceleration(0.01, 1.6, 0.64), -9.81 / 1.6 * 0.01, 1e-6);
  const double b = 0.4;
  EXPECT_NEAR(PendulumJointAcceleration(b, 1.6, 0.64),
              -(9.81 * b / 1.6) * std::sqrt(1.0 - std::pow(b * 0.64 / 1.6, 2)), 1e-12);
  EXPECT_DOUBLE_EQ(PendulumJointAcceleration(-b, 1.6, 0.64), -PendulumJointAcceleration(b, 1.6, 0.64));
}

TEST(Probe, CorrelationAndRmse) {
  const std::vector<double> a{1, 2, 3, 4};
  const std::vector<double> b{2, 4, 6, 8};
  const std::vector<double> c{4, 3, 2, 1};
  EXPECT_NEAR(Correlation(a, b), 1.0, 1e-12);
  EXPECT_NEAR(Correlation(a, c), -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(Correlation(a, {0, 0, 0, 0})));
  EXPECT_NEAR(Rmse(a, b), std::sqrt((1 + 4 + 9 + 16) / 4.0), 1e-12);
  const ProbeFit fit = FitProbe(a, b, {0, 0, 0, 0});
  EXPECT_NEAR(fit.r_pendulum, 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(fit.r_static));
  EXPECT_NEAR(fit.rmse_static, std::sqrt(30.0 / 4.0), 1e-12);
}

}  // namespace
}  // namespace pursuit::eval
