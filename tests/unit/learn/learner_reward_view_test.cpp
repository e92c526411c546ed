// learner.wfnn.reward: a WFNN learner that learns from another behaviour's steps reads its own
// reward and termination from the shared observation through one of the scenario's views; the
// steps the view does not take are not learned from.
#include <gtest/gtest.h>

#include <string>

#include "pursuit/core/config_node.hpp"
#include "pursuit/learn/hosted_learner.hpp"
#include "pursuit/learn/learner_configs.hpp"
#include "pursuit/learn/learners.hpp"

namespace pursuit::learn {
namespace {

// A view that takes steps whose first value is positive, and pays the second value.
LearnerSpec Spec() {
  LearnerSpec spec{2, {-1.0}, {1.0}, 0.1, {"mine", "pay"}, {}};
  spec.reward_views["own"] = [](const Eigen::VectorXd& o, const Eigen::VectorXd& /*a*/,
                                const Eigen::VectorXd& next,
                                bool terminated) -> std::optional<ViewedStep> {
    if (o[0] <= 0.0) return std::nullopt;
    return ViewedStep{next[1], terminated || next[1] < -5.0};
  };
  return spec;
}

LearnerConfigs Read(const std::string& yaml) {
  const auto root = core::ConfigNode::LoadString(yaml, "experiment.yaml");
  LearnerConfigs configs;
  ApplyLearnerSections(root, configs, 1);
  root.Problems().ThrowIfAny();
  return configs;
}

double CounterOf(const HostedLearner& l, const std::string& name) {
  for (const auto& [k, v] : l.Counters()) {
    if (k == name) return v;
  }
  return -1.0;
}

ExperienceStep Step(double mine, double pay) {
  ExperienceStep s;
  s.observation = (Eigen::VectorXd(2) << mine, 0.0).finished();
  s.action = (Eigen::VectorXd(1) << 0.1).finished();
  s.reward = 100.0;  // the env's: not the view's
  s.next_observation = (Eigen::VectorXd(2) << mine, pay).finished();
  return s;
}

TEST(LearnerRewardView, OnlyTheStepsTheViewTakesAreLearnedFrom) {
  LearnerConfigs configs = Read("learner: {wfnn: {reward: own, inputs: [mine, pay]}}");
  ASSERT_EQ(FitLearners(configs, Spec(), "wfnn"), "");
  ASSERT_TRUE(configs.wfnn_reward_view);
  const auto hosted = FindLearner("wfnn")->host(configs);
  for (int i = 0; i < 10; ++i) hosted->Receive(Step(i % 2 == 0 ? 1.0 : -1.0, -0.5), false, 0.0);
  EXPECT_EQ(CounterOf(*hosted, "replay_size"), 5.0);
  EXPECT_EQ(CounterOf(*hosted, "not_viewed"), 5.0);
}

TEST(LearnerRewardView, WithoutOneEveryStepIsLearnedFromWithTheEnvsReward) {
  LearnerConfigs configs = Read("learner: {wfnn: {inputs: [mine, pay]}}");
  ASSERT_EQ(FitLearners(configs, Spec(), "wfnn"), "");
  EXPECT_FALSE(configs.wfnn_reward_view);
  const auto hosted = FindLearner("wfnn")->host(configs);
  for (int i = 0; i < 10; ++i) hosted->Receive(Step(i % 2 == 0 ? 1.0 : -1.0, -0.5), false, 0.0);
  EXPECT_EQ(CounterOf(*hosted, "replay_size"), 10.0);
  EXPECT_EQ(CounterOf(*hosted, "not_viewed"), -1.0);  // not counted: no view
}

TEST(LearnerRewardView, AnUnknownViewIsRefusedWithTheViewsTheScenarioOffers) {
  LearnerConfigs configs = Read("learner: {wfnn: {reward: servo}}");
  std::string why = FitLearners(configs, Spec(), "wfnn");
  EXPECT_NE(why.find("learner.wfnn.reward names servo, which the scenario does not offer (it "
                     "offers own)"),
            std::string::npos)
      << why;
  LearnerSpec plain = Spec();
  plain.reward_views.clear();
  why = FitLearners(configs, plain, "wfnn");
  EXPECT_NE(why.find("it offers only its own reward"), std::string::npos) << why;
}

}  // namespace
}  // namespace pursuit::learn
