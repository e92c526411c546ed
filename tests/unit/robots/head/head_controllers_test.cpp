#include "pursuit/robots/head/head_controllers.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "pursuit/core/errors.hpp"
#include "pursuit/robots/head/head_robot.hpp"
#include "pursuit/robots/head/head_scenario.hpp"

namespace pursuit::learn {
namespace {

Matrix Obs(double theta_dot, double x_px, bool visible = true) {
  Matrix m(1, kHeadObservationSize);
  m << 0.0, theta_dot, x_px, 0.0, visible ? 1.0 : 0.0;
  return m;
}

// Simulates an ideal joint (velocity = command) towards a fixed target angle with TPM.
TEST(Tpm, ProfileIsTrapezoidalAndStopsAtTheTarget) {
  TpmConfig config;
  TpmController tpm(config);
  const double f = config.head.focal_px;
  const double dt = config.head.control_period_s;
  const double target = 0.5;  // rad
  double theta = 0.0;
  double v = 0.0;
  double peak = 0.0;
  int coasting_steps = 0;
  for (int step = 0; step < 60; ++step) {
    const double x_px = f * std::tan(target - theta);
    const double next = tpm.Act(Obs(v, x_px))(0, 0);
    EXPECT_LE(std::abs(next - v), config.acceleration * dt + 1e-9) << "step " << step;
    if (std::abs(next - config.ceiling_velocity) < 1e-9) ++coasting_steps;
    v = next;
    peak = std::max(peak, v);
    theta += v * dt;
  }
  EXPECT_NEAR(peak, config.ceiling_velocity, 1e-9);
  EXPECT_GT(coasting_steps, 0);
  EXPECT_NEAR(theta, target, 0.01);
  EXPECT_NEAR(v, 0.0, 0.2);
}

TEST(Tpm, DeceleratesWhenTheTargetIsLost) {
  TpmController tpm;
  EXPECT_NEAR(tpm.Act(Obs(1.0, 30.0, false))(0, 0), 1.0 - 8.0 / 15.0, 1e-9);
}

TEST(Proportional, CommandIsProportionalAndClipped) {
  ProportionalController p;
  const double f = HeadControllerConfig{}.focal_px;
  EXPECT_NEAR(p.Act(Obs(0.0, f * std::tan(0.1)))(0, 0), 0.4, 1e-9);
  EXPECT_NEAR(p.Act(Obs(0.0, -f * std::tan(0.1)))(0, 0), -0.4, 1e-9);
  EXPECT_NEAR(p.Act(Obs(0.0, f * 10.0))(0, 0), 2.0, 1e-9);
  EXPECT_EQ(p.Act(Obs(0.0, 50.0, false))(0, 0), 0.0);
}

TEST(Policies, BatchRowsAreIndependent) {
  TpmController tpm;
  Matrix batch(3, kHeadObservationSize);
  batch << 0, 0, 40, 0, 1,  //
      0, 0, -40, 0, 1,      //
      0, 0, 40, 0, 1;
  const Matrix a = tpm.Act(batch);
  ASSERT_EQ(a.rows(), 3);
  EXPECT_GT(a(0, 0), 0.0);
  EXPECT_LT(a(1, 0), 0.0);
  EXPECT_EQ(a(0, 0), a(2, 0));
}

TEST(HeadBaselines, MadeByNameForAScenarioAndUnknownNamesListTheKnownOnes) {
  const auto config = robots::head::BuildHeadScenario("head/swing", "", "test");
  EXPECT_EQ(robots::head::MakeHeadBaseline("tpm", config)->Name(), "tpm");
  try {
    robots::head::MakeHeadBaseline("pid", config);
    FAIL();
  } catch (const core::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("known: proportional, tpm"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pursuit::learn
