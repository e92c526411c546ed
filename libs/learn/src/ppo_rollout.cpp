#include "pursuit/learn/ppo_rollout.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pursuit::learn {

void ComputeGae(const double* rewards, const double* values, int n, double bootstrap_value,
                double gamma, double lambda, double* advantages) {
  double last = 0.0;
  double next_value = bootstrap_value;
  for (int t = n - 1; t >= 0; --t) {
    const double delta = rewards[t] + gamma * next_value - values[t];
    last = delta + gamma * lambda * last;
    advantages[t] = last;
    next_value = values[t];
  }
}

PpoRolloutBuffer::PpoRolloutBuffer(int observation_size, int action_size, int capacity_hint)
    : observation_size_(observation_size), action_size_(action_size) {
  if (capacity_hint > 0) {
    const auto cap = static_cast<size_t>(capacity_hint);
    observations_.reserve(cap * static_cast<size_t>(observation_size));
    actions_.reserve(cap * static_cast<size_t>(action_size));
    rewards_.reserve(cap);
    values_.reserve(cap);
    log_probs_.reserve(cap);
  }
}

void PpoRolloutBuffer::Add(const PpoStep& step) {
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument("PPO step of episode " + std::to_string(step.episode_id) + ": " +
                                what);
  };
  if (step.observation.size() != observation_size_) {
    fail("observation has " + std::to_string(step.observation.size()) + " values, expected " +
         std::to_string(observation_size_));
  }
  if (step.action.size() != action_size_) {
    fail("action has " + std::to_string(step.action.size()) + " values, expected " +
         std::to_string(action_size_));
  }
  if (!step.observation.allFinite()) fail("observation is not finite");
  if (!step.action.allFinite()) fail("action is not finite");
  if (!std::isfinite(step.reward)) fail("reward is not finite");
  if (!std::isfinite(step.value)) fail("value is not finite");
  if (!std::isfinite(step.log_prob)) fail("log_prob is not finite");
  const bool terminal = step.terminal;
  const bool truncated = step.truncated && !terminal;
  if (step.next_observation.size() != 0 && step.next_observation.size() != observation_size_) {
    fail("next_observation has " + std::to_string(step.next_observation.size()) +
         " values, expected " + std::to_string(observation_size_) + " (or none)");
  }
  if (truncated && step.next_observation.size() == 0) {
    fail("truncated but no next_observation to bootstrap from");
  }
  if (step.next_observation.size() != 0 && !step.next_observation.allFinite()) {
    fail("next_observation is not finite");
  }

  const int index = Size();
  observations_.insert(observations_.end(), step.observation.data(),
                       step.observation.data() + observation_size_);
  actions_.insert(actions_.end(), step.action.data(), step.action.data() + action_size_);
  rewards_.push_back(step.reward);
  values_.push_back(step.value);
  log_probs_.push_back(step.log_prob);

  auto it = open_.find(step.episode_id);
  if (it == open_.end()) {
    PpoSegment seg;
    seg.episode_id = step.episode_id;
    segments_.push_back(std::move(seg));
    it = open_.emplace(step.episode_id, segments_.size() - 1).first;
  }
  PpoSegment& seg = segments_[it->second];
  seg.steps.push_back(index);
  seg.next_observation = step.next_observation;
  if (terminal || truncated) {
    seg.end = terminal ? PpoSegmentEnd::kTerminal : PpoSegmentEnd::kTruncated;
    open_.erase(it);
  }
}

void PpoRolloutBuffer::Clear() {
  observations_.clear();
  actions_.clear();
  rewards_.clear();
  values_.clear();
  log_probs_.clear();
  segments_.clear();
  open_.clear();
}

void PpoRolloutBuffer::ComputeAdvantages(double gamma, double lambda,
                                         const std::vector<double>& bootstrap,
                                         Eigen::VectorXd& advantages,
                                         Eigen::VectorXd& returns) const {
  if (bootstrap.size() != segments_.size()) {
    throw std::invalid_argument(
        "PpoRolloutBuffer::ComputeAdvantages: need one bootstrap value "
        "per segment");
  }
  advantages.resize(Size());
  returns.resize(Size());
  std::vector<double> r, v, a;
  for (size_t s = 0; s < segments_.size(); ++s) {
    const auto& steps = segments_[s].steps;
    const int n = static_cast<int>(steps.size());
    r.resize(steps.size());
    v.resize(steps.size());
    a.resize(steps.size());
    for (int t = 0; t < n; ++t) {
      r[static_cast<size_t>(t)] = rewards_[static_cast<size_t>(steps[static_cast<size_t>(t)])];
      v[static_cast<size_t>(t)] = values_[static_cast<size_t>(steps[static_cast<size_t>(t)])];
    }
    ComputeGae(r.data(), v.data(), n, bootstrap[s], gamma, lambda, a.data());
    for (int t = 0; t < n; ++t) {
      const int i = steps[static_cast<size_t>(t)];
      advantages[i] = a[static_cast<size_t>(t)];
      returns[i] = a[static_cast<size_t>(t)] + v[static_cast<size_t>(t)];
    }
  }
}

}  // namespace pursuit::learn
