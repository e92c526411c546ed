#pragma once
// A learner's own reading of a transition (seed 001 §6): when behaviours share experience, each
// computes its reward and termination from the shared observation, whoever acted. A scenario
// offers its views by name (robots::Scenario::RewardViews); `learner.wfnn.reward` picks one.

#include <Eigen/Core>

#include <functional>
#include <map>
#include <optional>
#include <string>

namespace pursuit::learn {

struct ViewedStep {
  double reward = 0.0;
  bool terminated = false;
};

// nullopt: the transition is not this behaviour's to learn from (a servo learner's, for a step
// in which no target was tracked). `terminated` is the env's own.
using RewardView = std::function<std::optional<ViewedStep>(
    const Eigen::VectorXd& observation, const Eigen::VectorXd& action,
    const Eigen::VectorXd& next_observation, bool terminated)>;
using RewardViews = std::map<std::string, RewardView>;

}  // namespace pursuit::learn
