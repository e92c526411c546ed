// Adam against a hand computation of two steps (Baselines MpiAdam's update).

#include "pursuit/learn/adam.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "pursuit/core/errors.hpp"

namespace pursuit::learn {
namespace {

TEST(AdamTest, TwoStepsMatchHandComputation) {
  Adam adam(2);
  Eigen::VectorXd x(2), g(2);
  x << 1.0, -2.0;
  g << 0.5, -1.0;
  adam.Step(x, g, 0.1);
  // t = 1: m = 0.1 g = (0.05, -0.1), v = 0.001 g^2 = (0.00025, 0.001),
  // a = 0.1 sqrt(1 - 0.999) / (1 - 0.9) = sqrt(0.001) = 0.0316227766...
  // step = a m / (sqrt(v) + 1e-8): m / sqrt(v) = (+-sqrt(10)), so step ~= (0.1, -0.1).
  const double a1 = std::sqrt(0.001);
  const double s0 = a1 * 0.05 / (std::sqrt(0.00025) + 1e-8);
  const double s1 = a1 * -0.1 / (std::sqrt(0.001) + 1e-8);
  EXPECT_NEAR(x[0], 1.0 - s0, 1e-15);
  EXPECT_NEAR(x[1], -2.0 - s1, 1e-15);
  EXPECT_NEAR(x[0], 0.9, 1e-6);
  EXPECT_NEAR(x[1], -1.9, 1e-6);
  EXPECT_NEAR(adam.FirstMoment()[0], 0.05, 1e-15);
  EXPECT_NEAR(adam.SecondMoment()[1], 0.001, 1e-15);

  // t = 2 with g = (-1, 0) and step size 0.05.
  const Eigen::VectorXd x1 = x;
  g << -1.0, 0.0;
  adam.Step(x, g, 0.05);
  const double m0 = 0.9 * 0.05 + 0.1 * -1.0, m1 = 0.9 * -0.1;
  const double v0 = 0.999 * 0.00025 + 0.001 * 1.0, v1 = 0.999 * 0.001;
  const double a2 = 0.05 * std::sqrt(1.0 - 0.999 * 0.999) / (1.0 - 0.9 * 0.9);
  EXPECT_NEAR(x[0], x1[0] - a2 * m0 / (std::sqrt(v0) + 1e-8), 1e-15);
  EXPECT_NEAR(x[1], x1[1] - a2 * m1 / (std::sqrt(v1) + 1e-8), 1e-15);
  EXPECT_EQ(adam.StepCount(), 2);
}

TEST(AdamTest, FloatInstantiationAgrees) {
  AdamF adam(1);
  Eigen::VectorXf x(1), g(1);
  x << 1.0F;
  g << 0.5F;
  adam.Step(x, g, 0.1);
  EXPECT_NEAR(x[0], 0.9F, 1e-5F);
}

TEST(AdamTest, SerializeRoundTripAndSizeCheck) {
  Adam adam(3);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(3), g = Eigen::VectorXd::LinSpaced(3, -1, 1);
  adam.Step(x, g, 0.01);
  std::stringstream ss;
  adam.Serialize(ss);
  Adam copy(3);
  copy.Deserialize(ss);
  EXPECT_EQ(copy.StepCount(), 1);
  EXPECT_EQ(copy.FirstMoment(), adam.FirstMoment());
  EXPECT_EQ(copy.SecondMoment(), adam.SecondMoment());
  std::stringstream again;
  adam.Serialize(again);
  Adam wrong(4);
  EXPECT_THROW(wrong.Deserialize(again), core::UsageError);
  EXPECT_THROW(adam.Step(x, Eigen::VectorXd::Zero(2), 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace pursuit::learn
