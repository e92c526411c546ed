// A behaviour that learns from a shared observation. learner.wfnn.inputs: it picks its values by
// name; the others reach the network as 0, so they cannot move its actions. learner.wfnn.reward:
// it reads its own reward and termination through one of the scenario's views, and the steps the
// view does not take are not learned from.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "pursuit/core/config_node.hpp"
#include "counter_of.hpp"
#include "pursuit/learn/hosted_learner.hpp"
#include "pursuit/learn/learner_configs.hpp"
#include "pursuit/learn/learners.hpp"
#include "pursuit/learn/wfnn.hpp"

namespace pursuit::learn {
namespace {

LearnerSpec Spec() {
  return {4, {-1.0}, {1.0}, 0.1, {"grid", "x", "y", "t"}, {}};
}

LearnerConfigs Read(const std::string& yaml) {
  const auto root = core::ConfigNode::LoadString(yaml, "experiment.yaml");
  LearnerConfigs configs;
  ApplyLearnerSections(root, configs, 1);
  root.Problems().ThrowIfAny();
  return configs;
}

TEST(LearnerInputs, NamedInputsAreKeptAndTheRestIgnored) {
  LearnerConfigs configs = Read("learner: {wfnn: {inputs: [x, t]}}");
  EXPECT_EQ(FitLearners(configs, Spec(), "wfnn"), "");
  ASSERT_EQ(configs.wfnn.state_scale.size(), 4U);
  WfnnLearner wfnn(configs.wfnn);
  wfnn.SetExploration(false);
  Matrix a(2, 4), b(2, 4);
  a << 0.3, 0.5, -0.2, 0.1, -5.0, 0.5, 9.0, 0.1;  // same x and t, other grid and y
  b << 0.9, 0.5, 0.7, 0.1, 2.0, 0.5, -3.0, 0.1;
  const Matrix ua = wfnn.Act(a), ub = wfnn.Act(b);
  EXPECT_EQ(ua, ub);
  Matrix c = a;
  c(0, 1) = -0.5;  // another x: another action
  EXPECT_NE(wfnn.Act(c)(0, 0), ua(0, 0));
}

TEST(LearnerInputs, AnUnknownNameIsRefusedWithTheNamesTheScenarioObserves) {
  LearnerConfigs configs = Read("learner: {wfnn: {inputs: [x, z]}}");
  const std::string why = FitLearners(configs, Spec(), "wfnn");
  EXPECT_NE(why.find("learner.wfnn.inputs names z, which the scenario does not observe (it "
                     "observes grid, x, y, t)"),
            std::string::npos)
      << why;
}

TEST(LearnerInputs, InputsAndAStateScaleTogetherAreAProblemOfTheFile) {
  try {
    Read("learner: {wfnn: {inputs: [x], state_scale: [1, 1, 1, 1]}}");
    FAIL() << "accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("set either inputs or state_scale/state_offset"),
              std::string::npos)
        << e.what();
  }
}

// A view that takes steps whose first value is positive, and pays the second value.
LearnerSpec ViewSpec() {
  LearnerSpec spec{2, {-1.0}, {1.0}, 0.1, {"mine", "pay"}, {}};
  spec.reward_views["own"] = [](const Eigen::VectorXd& o, const Eigen::VectorXd& /*a*/,
                                const Eigen::VectorXd& next,
                                bool terminated) -> std::optional<ViewedStep> {
    if (o[0] <= 0.0) return std::nullopt;
    return ViewedStep{next[1], terminated || next[1] < -5.0};
  };
  return spec;
}

ExperienceStep Step(double mine, double pay) {
  ExperienceStep s;
  s.observation = (Eigen::VectorXd(2) << mine, 0.0).finished();
  s.action = (Eigen::VectorXd(1) << 0.1).finished();
  s.reward = 100.0;  // the env's: not the view's
  s.next_observation = (Eigen::VectorXd(2) << mine, pay).finished();
  return s;
}

// A learner fitted to ViewSpec(), given 10 steps: 5 the view takes, 5 it does not.
std::unique_ptr<HostedLearner> HostedAfterTenSteps(LearnerConfigs& configs) {
  EXPECT_EQ(FitLearners(configs, ViewSpec(), "wfnn"), "");
  auto hosted = FindLearner("wfnn")->host(configs);
  for (int i = 0; i < 10; ++i) hosted->Receive(Step(i % 2 == 0 ? 1.0 : -1.0, -0.5), false, 0.0);
  return hosted;
}

TEST(LearnerRewardView, OnlyTheStepsTheViewTakesAreLearnedFrom) {
  LearnerConfigs configs = Read("learner: {wfnn: {reward: own, inputs: [mine, pay]}}");
  const auto hosted = HostedAfterTenSteps(configs);
  EXPECT_TRUE(configs.wfnn_reward_view);
  EXPECT_EQ(CounterOf(*hosted, "replay_size"), 5.0);
  EXPECT_EQ(CounterOf(*hosted, "not_viewed"), 5.0);
}

TEST(LearnerRewardView, WithoutOneEveryStepIsLearnedFromWithTheEnvsReward) {
  LearnerConfigs configs = Read("learner: {wfnn: {inputs: [mine, pay]}}");
  const auto hosted = HostedAfterTenSteps(configs);
  EXPECT_FALSE(configs.wfnn_reward_view);
  EXPECT_EQ(CounterOf(*hosted, "replay_size"), 10.0);
  EXPECT_EQ(CounterOf(*hosted, "not_viewed"), -1.0);  // not counted: no view
}

TEST(LearnerRewardView, AnUnknownViewIsRefusedWithTheViewsTheScenarioOffers) {
  LearnerConfigs configs = Read("learner: {wfnn: {reward: servo}}");
  std::string why = FitLearners(configs, ViewSpec(), "wfnn");
  EXPECT_NE(why.find("learner.wfnn.reward names servo, which the scenario does not offer (it "
                     "offers own)"),
            std::string::npos)
      << why;
  LearnerSpec plain = ViewSpec();
  plain.reward_views.clear();
  why = FitLearners(configs, plain, "wfnn");
  EXPECT_NE(why.find("it offers only its own reward"), std::string::npos) << why;
}

}  // namespace
}  // namespace pursuit::learn
