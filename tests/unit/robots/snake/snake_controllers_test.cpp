// gait-steer: bearing from the one-hot row, the bias law (sign, proportionality of the applied
// offset, saturation and range), the lost-target rule, and the Policy contract.

#include "pursuit/robots/snake/snake_controllers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "pursuit/core/errors.hpp"

namespace pursuit::learn {
namespace {

constexpr double kPi = std::numbers::pi;

// The env's offset(b) (sim::SlitheringGaitConfig's bias reading) with the default config.
double Offset(double b, const SnakeControllerConfig& c = {}) {
  const double r = c.bias_min_radius_m;
  return std::abs(b) >= r ? c.module_length_m / b : c.module_length_m * b / (r * r);
}

std::vector<float> Row(std::initializer_list<int> red_columns, int width = 32) {
  std::vector<float> row(static_cast<size_t>(width), 0.0F);
  for (int c : red_columns) row[static_cast<size_t>(c)] = 1.0F;
  return row;
}

// A 49-value observation with red pixels at `red_columns` and every commanded joint target set
// to `commanded` (rad).
Matrix Observation(std::initializer_list<int> red_columns, double commanded = 0.0) {
  Matrix obs = Matrix::Zero(1, kSnakeObservationSize);
  for (int c : red_columns) obs(0, c) = 1.0;
  for (int k = 0; k < 8; ++k) obs(0, 32 + 8 + k) = commanded;
  obs(0, 48) = 1.8;  // head speed
  return obs;
}

TEST(SnakeBearingFromRow, PinholeAngleOfTheCentroid) {
  bool visible = false;
  // f = 16 / tan(45 deg) = 16 px. Column 0's centre is 15.5 px left of the axis.
  auto row = Row({0});
  EXPECT_NEAR(SnakeBearingFromRow(row.data(), 32, 90.0, &visible), std::atan(15.5 / 16.0), 1e-12);
  EXPECT_TRUE(visible);
  // Columns 15 and 16 straddle the axis: bearing 0.
  row = Row({15, 16});
  EXPECT_NEAR(SnakeBearingFromRow(row.data(), 32, 90.0, &visible), 0.0, 1e-12);
  // Right of centre is negative; the centroid of 24..27 is 25.5, 10 px right of the axis.
  row = Row({24, 25, 26, 27});
  EXPECT_NEAR(SnakeBearingFromRow(row.data(), 32, 90.0, &visible), -std::atan(10.0 / 16.0), 1e-12);
  // Another field of view: 60 deg -> f = 16 / tan(30 deg).
  row = Row({31});
  EXPECT_NEAR(SnakeBearingFromRow(row.data(), 32, 60.0, &visible),
              -std::atan(15.5 * std::tan(kPi / 6) / 16.0), 1e-12);
  // The outermost pixel centres lie inside the field of view.
  row = Row({0});
  EXPECT_LT(SnakeBearingFromRow(row.data(), 32, 90.0, nullptr), kPi / 4);
}

TEST(SnakeBearingFromRow, NoRedPixelIsInvisible) {
  bool visible = true;
  const auto row = Row({});
  EXPECT_EQ(SnakeBearingFromRow(row.data(), 32, 90.0, &visible), 0.0);
  EXPECT_FALSE(visible);
  EXPECT_EQ(SnakeBearingFromRow(row.data(), 32, 90.0, nullptr), 0.0);  // null flag is allowed
}

TEST(SnakeBiasForCurvature, AppliedOffsetIsModuleLengthTimesCurvatureUpToSaturation) {
  const SnakeControllerConfig c;
  for (double kappa : {-2.0, -1.0, -0.3, -0.1, -0.05, -0.01, 0.0, 0.01, 0.099, 0.1, 0.5, 1.9}) {
    const double b = SnakeBiasForCurvature(kappa, c);
    EXPECT_NEAR(Offset(b, c), c.module_length_m * kappa, 1e-12) << "kappa " << kappa;
    EXPECT_LE(std::abs(b), c.max_bias);
    if (kappa != 0.0) {
      EXPECT_EQ(b > 0.0, kappa > 0.0) << "b > 0 turns left";
    }
  }
  // The radius branch: b is the turning radius.
  EXPECT_NEAR(SnakeBiasForCurvature(0.5, c), 2.0, 1e-12);
  EXPECT_NEAR(SnakeBiasForCurvature(-0.2, c), -5.0, 1e-12);
  // Saturation at the sharpest radius.
  EXPECT_EQ(SnakeBiasForCurvature(50.0, c), c.bias_min_radius_m);
  EXPECT_EQ(SnakeBiasForCurvature(-50.0, c), -c.bias_min_radius_m);
  // Straighter than max_bias: the branch near 0.
  EXPECT_EQ(SnakeBiasForCurvature(0.0, c), 0.0);
  EXPECT_NEAR(SnakeBiasForCurvature(0.05, c), 0.05 * 0.25, 1e-12);
  EXPECT_LT(std::abs(SnakeBiasForCurvature(0.0999, c)), c.bias_min_radius_m);
  EXPECT_NEAR(SnakeBiasForCurvature(0.1, c), c.max_bias, 1e-9);
}

TEST(GaitSteerController, TurnsTowardsTheTarget) {
  SnakeControllerConfig config;
  config.steer_gain = 1.0;
  GaitSteerController policy(config);
  EXPECT_EQ(policy.Name(), "gait-steer");
  EXPECT_EQ(policy.ObservationSize(), kSnakeObservationSize);
  EXPECT_EQ(policy.ActionSize(), 1);
  EXPECT_EQ(policy.Version(), 0U);

  const double left = policy.Act(Observation({4, 5}))(0, 0);
  const double right = policy.Act(Observation({26, 27}))(0, 0);
  EXPECT_GT(left, 0.0);
  EXPECT_LT(right, 0.0);
  EXPECT_NEAR(left, -right, 1e-12);  // mirror image
  // Bearing atan(11 / 16) rad, gain 1 -> curvature 0.602/m -> radius 1.66 m.
  EXPECT_NEAR(left, 1.0 / std::atan(11.0 / 16.0), 1e-9);
  // Dead ahead: straight (b = 0, offset 0).
  EXPECT_EQ(policy.Act(Observation({15, 16}))(0, 0), 0.0);
  // Nearly ahead: |b| is either large (radius branch) or near 0, and the offset is small.
  const double almost = policy.Act(Observation({15}))(0, 0);
  EXPECT_GT(almost, 0.0);
  EXPECT_LT(std::abs(Offset(almost)), 0.35 * 0.05);
  // Further off the axis turns more sharply (a larger applied offset).
  EXPECT_GT(Offset(policy.Act(Observation({0}))(0, 0)), Offset(left));
}

TEST(GaitSteerController, ActionStaysInRange) {
  SnakeControllerConfig config;
  config.steer_gain = 100.0;  // saturates everywhere off the axis
  GaitSteerController policy(config);
  for (int c = 0; c < 32; ++c) {
    const double b = policy.Act(Observation({c}))(0, 0);
    EXPECT_LE(std::abs(b), config.max_bias) << "column " << c;
    EXPECT_EQ(std::abs(b), config.bias_min_radius_m) << "column " << c;
    EXPECT_EQ(b > 0.0, c < 16) << "column " << c;
  }
}

TEST(GaitSteerController, LostTargetKeepsTurningTheWayTheLastCommandBent) {
  GaitSteerController search;
  // Commanded targets bent left (the last offset was positive): search to the left, sharply.
  EXPECT_EQ(search.Act(Observation({}, 0.3))(0, 0), 0.5);
  EXPECT_EQ(search.Act(Observation({}, -0.3))(0, 0), -0.5);
  SnakeControllerConfig straight_config;
  straight_config.search_when_lost = false;
  GaitSteerController straight(straight_config);
  EXPECT_EQ(straight.Act(Observation({}, 0.3))(0, 0), 0.0);
}

TEST(GaitSteerController, BatchRowsAreIndependent) {
  GaitSteerController policy;
  Matrix batch(3, kSnakeObservationSize);
  batch.row(0) = Observation({2}).row(0);
  batch.row(1) = Observation({}, -0.2).row(0);
  batch.row(2) = Observation({30}).row(0);
  const Matrix a = policy.Act(batch);
  ASSERT_EQ(a.rows(), 3);
  EXPECT_EQ(a(0, 0), policy.Act(Observation({2}))(0, 0));
  EXPECT_EQ(a(1, 0), policy.Act(Observation({}, -0.2))(0, 0));
  EXPECT_EQ(a(2, 0), policy.Act(Observation({30}))(0, 0));
  EXPECT_THROW(policy.Act(Matrix::Zero(1, 48)), std::invalid_argument);
}

TEST(GaitSteerController, InvalidConfigIsRejected) {
  SnakeControllerConfig c;
  c.steer_gain = -1.0;
  c.bias_min_radius_m = 20.0;
  try {
    GaitSteerController policy(c);
    FAIL();
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.Problems().size(), 2U) << e.what();
  }
}

}  // namespace
}  // namespace pursuit::learn
