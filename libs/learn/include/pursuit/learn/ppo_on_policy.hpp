#pragma once
// PPO served to many parallel environments with exactly on-policy batches.
//
// Baselines PPO1 gathers timesteps_per_batch steps with one policy, then updates. With many envs
// acting through a pipeline the steps of one policy version arrive interleaved and late, so this
// host keeps the batch on-policy by construction:
//   1. Act() answers at most Quota() rows with the current version and records, per step key
//      (episode, attempt, step), the raw Gaussian sample, its log-prob and V(observation);
//   2. once the batch's quota is acted, no more rows are answered (the caller holds their
//      observations: the envs wait, as the single env of Baselines waits during an update);
//   3. AddOutcome() pairs each step's reward and next observation with its record; when all of
//      the batch's steps are paired the PPO update runs and the next version starts acting.
// Outcomes of older versions (a step acted before the update whose outcome came after it cannot
// happen in lock-step, but an attempt re-run after a fault can) are dropped and counted. If
// outcomes stop arriving (an episode's attempt was abandoned), Expire() updates with the steps
// that did arrive, so that a dead simulator never stalls learning. After max_iterations updates
// the host acts with the final policy and learns no more.

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <optional>
#include <memory>
#include <tuple>
#include <vector>

#include "pursuit/learn/hosted_learner.hpp"
#include "pursuit/learn/ppo_learner.hpp"

namespace pursuit::learn {

using PpoStepKey = StepKey;

struct PpoHostCounters {
  int64_t iterations = 0;
  int64_t acted = 0;             // rows answered
  int64_t paired = 0;            // outcomes that entered a batch
  int64_t dropped_outcomes = 0;  // outcomes of no recorded step (old version, other run)
  int64_t expired_updates = 0;   // updates made by Expire() with a partial batch
  int64_t abandoned_steps = 0;   // acted steps whose outcome never came
};

class PpoOnPolicyHost {
 public:
  // `learner` may be restored from a checkpoint. max_iterations <= 0: unlimited.
  PpoOnPolicyHost(std::unique_ptr<PpoLearner> learner, int64_t max_iterations);

  // Rows the current version may still answer before its batch is complete (a large number once
  // max_iterations are done).
  int Quota() const;
  // Acts for keys.size() rows of `observations` (n x ObservationSize(), n <= Quota()); returns
  // the clipped actions. Precondition checked with std::invalid_argument.
  Matrix Act(const std::vector<PpoStepKey>& keys, const Matrix& observations);
  // The outcome of an acted step; returns the update's statistics when it completed the batch.
  std::optional<PpoUpdateStats> AddOutcome(const PpoStepKey& key, double reward, bool terminated,
                                           bool truncated,
                                           const Eigen::VectorXd& next_observation,
                                           double now_s);
  // When the batch's quota is acted but some outcomes have not come for `timeout_s` since the
  // last one, gives up on them and updates with what arrived (nothing when none did).
  std::optional<PpoUpdateStats> Expire(double now_s, double timeout_s);

  bool Done() const { return max_iterations_ > 0 && learner_->Iterations() >= max_iterations_; }
  const PpoLearner& Learner() const { return *learner_; }
  PpoLearner& MutableLearner() { return *learner_; }
  const PpoHostCounters& Counters() const { return counters_; }
  const std::optional<PpoUpdateStats>& LastUpdate() const { return last_update_; }

 private:
  struct Acted {
    Eigen::VectorXd observation;
    Eigen::VectorXd raw_action;
    double log_prob = 0.0;
    double value = 0.0;
  };
  PpoUpdateStats RunUpdate();

  std::unique_ptr<PpoLearner> learner_;
  int64_t max_iterations_;
  int acted_this_version_ = 0;
  std::map<PpoStepKey, Acted> pending_;  // acted in this version, outcome not yet paired
  double last_outcome_s_ = 0.0;
  PpoHostCounters counters_;
  std::optional<PpoUpdateStats> last_update_;
};

}  // namespace pursuit::learn
