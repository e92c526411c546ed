#include "pursuit/learn/ppo_on_policy.hpp"

#include <limits>
#include <stdexcept>

namespace pursuit::learn {

PpoOnPolicyHost::PpoOnPolicyHost(std::unique_ptr<PpoLearner> learner, int64_t max_iterations)
    : learner_(std::move(learner)), max_iterations_(max_iterations) {
  if (!learner_) throw std::invalid_argument("PpoOnPolicyHost: no learner");
  learner_->SetExploration(true);
}

int PpoOnPolicyHost::Quota() const {
  if (Done()) return std::numeric_limits<int>::max();
  return std::max(0, learner_->Config().timesteps_per_batch - acted_this_version_);
}

Matrix PpoOnPolicyHost::Act(const std::vector<PpoStepKey>& keys, const Matrix& observations) {
  if (static_cast<Eigen::Index>(keys.size()) != observations.rows()) {
    throw std::invalid_argument("PpoOnPolicyHost::Act: one key per observation row");
  }
  if (static_cast<int>(keys.size()) > Quota()) {
    throw std::invalid_argument("PpoOnPolicyHost::Act: more rows than the batch's quota");
  }
  PpoActResult result = learner_->ActDetailed(observations);
  counters_.acted += static_cast<int64_t>(keys.size());
  if (Done()) return std::move(result.actions);
  for (size_t i = 0; i < keys.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    Acted a;
    a.observation = observations.row(r).transpose();
    a.raw_action = result.raw_actions.row(r).transpose();
    a.log_prob = result.log_probs(r);
    a.value = result.values(r);
    pending_[keys[i]] = std::move(a);
  }
  acted_this_version_ += static_cast<int>(keys.size());
  return std::move(result.actions);
}

std::optional<PpoUpdateStats> PpoOnPolicyHost::AddOutcome(const PpoStepKey& key, double reward,
                                                          bool terminated, bool truncated,
                                                          const Eigen::VectorXd& next_observation,
                                                          double now_s) {
  auto it = pending_.find(key);
  if (it == pending_.end()) {
    ++counters_.dropped_outcomes;
    return std::nullopt;
  }
  PpoStep step;
  // Attempts of one episode are separate segments: a retry never continues a failed attempt.
  step.episode_id = (key.episode_id << 16) | key.attempt;
  step.observation = std::move(it->second.observation);
  step.action = std::move(it->second.raw_action);
  step.reward = reward;
  step.terminal = terminated;
  step.truncated = truncated && !terminated;
  step.value = it->second.value;
  step.log_prob = it->second.log_prob;
  step.next_observation = next_observation;
  pending_.erase(it);
  learner_->AddStep(step);
  ++counters_.paired;
  last_outcome_s_ = now_s;
  if (acted_this_version_ >= learner_->Config().timesteps_per_batch && pending_.empty()) {
    return RunUpdate();
  }
  return std::nullopt;
}

std::optional<PpoUpdateStats> PpoOnPolicyHost::Expire(double now_s, double timeout_s) {
  if (Done() || acted_this_version_ < learner_->Config().timesteps_per_batch ||
      pending_.empty() || now_s - last_outcome_s_ < timeout_s) {
    return std::nullopt;
  }
  counters_.abandoned_steps += static_cast<int64_t>(pending_.size());
  pending_.clear();
  ++counters_.expired_updates;
  if (learner_->BufferedSteps() == 0) {  // nothing to learn from: start the batch again
    acted_this_version_ = 0;
    return std::nullopt;
  }
  return RunUpdate();
}

PpoUpdateStats PpoOnPolicyHost::RunUpdate() {
  PpoUpdateStats stats = learner_->Update();
  ++counters_.iterations;
  acted_this_version_ = 0;
  pending_.clear();
  last_update_ = stats;
  return stats;
}

}  // namespace pursuit::learn
