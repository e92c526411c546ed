// Policies of the built-in robots: each baseline acts where it can and is refused, naming the
// policy and the scenario, where it cannot.
#include <gtest/gtest.h>

#include "pursuit/core/errors.hpp"
#include "pursuit/robots/policies.hpp"
#include "pursuit/robots/registry.hpp"

namespace pursuit::robots {
namespace {

std::string Refusal(const std::string& policy, const std::string& scenario,
                    const std::string& overrides = "") {
  try {
    MakePolicy(policy, *Robots().Build(scenario, overrides, "test"), Robots());
  } catch (const core::UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(Policies, GaitSteerIsRefusedInADirectModeSnakeScenario) {
  const std::string e = Refusal("gait-steer", "snake/train", "mode: direct");
  EXPECT_NE(e.find("gait-steer"), std::string::npos) << e;
  EXPECT_NE(e.find("snake/train"), std::string::npos) << e;
  EXPECT_NE(e.find("mode is direct"), std::string::npos) << e;
}

TEST(Policies, GaitSteerActsInBothIndirectModes) {
  EXPECT_EQ(Refusal("gait-steer", "snake/train", "mode: indirect"), "");
  const auto plus = Robots().Build("snake/eval", "mode: indirect-plus", "test");
  const auto policy = MakePolicy("gait-steer", *plus, Robots());
  EXPECT_EQ(policy->ActionSize(), 3);  // bias, and the nominal frequency and amplitude (0, 0)
  const learn::Matrix a = policy->Act(learn::Matrix::Zero(2, policy->ObservationSize()));
  EXPECT_EQ(a(0, 1), 0.0);
  EXPECT_EQ(a(1, 2), 0.0);
}

TEST(Policies, ABaselineOfAnotherRobotIsRefused) {
  const std::string e = Refusal("tpm", "snake/eval");
  EXPECT_NE(e.find("tpm is a baseline of the head and cannot act in scenario snake/eval"),
            std::string::npos)
      << e;
  const std::string g = Refusal("gait-steer", "head/swing");
  EXPECT_NE(g.find("gait-steer is a baseline of the snake and cannot act in scenario head/swing"),
            std::string::npos)
      << g;
}

TEST(Policies, WfnnWithTheHeadsStateScalingIsRefusedOnTheSnake) {
  const std::string e = Refusal("wfnn", "snake/train");
  EXPECT_NE(e.find("policy wfnn cannot act in scenario snake/train"), std::string::npos) << e;
  EXPECT_EQ(Refusal("wfnn", "head/static"), "");
}

TEST(Policies, UnknownNamesListTheKnownPolicies) {
  const std::string e = Refusal("pid", "head/swing");
  EXPECT_NE(e.find("policy 'pid' is neither a built-in controller (known: gait-steer, hardwired, "
                   "hardwired-servo, hardwired-wander, ppo, proportional, tpm, wfnn, wfnn-team) nor an "
                   "existing checkpoint file"),
            std::string::npos)
      << e;
}

TEST(Policies, HeadBaselinesAreCalibratedForTheScenario) {
  const auto slow = Robots().Build("head/swing", "joint: {max_velocity: 0.5}", "test");
  EXPECT_DOUBLE_EQ(slow->Action().high[0], 0.5);
  const auto tpm = MakePolicy("tpm", *slow, Robots());
  learn::Matrix far(1, 5);
  far << 0.0, 0.0, 70.0, 0.0, 1.0;  // target far right: the command saturates at the ceiling
  EXPECT_LE(std::abs(tpm->Act(far)(0, 0)), 0.5 + 1e-12);
}

}  // namespace
}  // namespace pursuit::robots
