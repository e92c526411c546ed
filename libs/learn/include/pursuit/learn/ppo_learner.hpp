#pragma once
// PPO with the clipped surrogate objective, as OpenAI Baselines' PPO1 (pposgd_simple) with
// MlpPolicy, the algorithm of seed 002 (Table 5.1 hyperparameters in PpoConfig).
//
// Acting: observations are normalised by the running mean/std (clip +-5) and the policy samples
// a ~ N(mu(x), diag(e^s)^2). Act() returns the sample clipped to the action bounds;
// ActDetailed()/ActSingle() also return the raw sample, its log-prob and V(x). Store the raw
// sample in the PpoStep (log-probs are of the raw sample, as in Baselines where the env clips).
//
// Learning, one Update() per batch of timesteps_per_batch steps (AddStep() says when):
//   1. GAE(lambda) advantages and value targets per episode segment with the values from acting
//      time (truncated segments bootstrap with V(final observation), see ppo_rollout.hpp);
//   2. advantages standardised over the batch: (A - mean) / std;
//   3. the observation normaliser is updated with the batch's observations;
//   4. old log-probs are recomputed with the current weights and the updated normaliser (this is
//      what Baselines' oldpi, a copy of pi including its ob_rms, computes);
//   5. multiplier m = schedule(timesteps so far); for optim_epochs epochs over the batch shuffled
//      into minibatches of optim_batch_size (a remainder smaller than a minibatch is dropped, as
//      Baselines' Dataset), Adam(step size optim_stepsize * m) on
//      L = L_clip(eps = clip_param * m) - entropy_coeff * H + mean (V - R)^2;
//   6. statistics are evaluated over the whole batch with the new weights.
// Timesteps advance by the batch size (Baselines counts finished episodes' lengths).
//
// Not thread-safe: acting and learning reuse preallocated buffers.

#include <Eigen/Dense>
#include <algorithm>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "pursuit/learn/adam.hpp"
#include "pursuit/learn/policy.hpp"
#include "pursuit/learn/ppo_config.hpp"
#include "pursuit/learn/ppo_networks.hpp"
#include "pursuit/learn/ppo_rollout.hpp"
#include "pursuit/learn/running_mean_std.hpp"

namespace pursuit::learn {

// How a PPO checkpoint begins (followed by a NUL byte).
inline constexpr std::string_view kPpoMagic = "PURSPPO";

struct PpoActResult {
  Matrix raw_actions;         // n x action_size: the Gaussian samples (or means)
  Matrix actions;             // n x action_size: raw_actions clipped to the action bounds
  Eigen::VectorXd log_probs;  // n: log pi(raw action | observation)
  Eigen::VectorXd values;     // n: V(observation)
};

struct PpoUpdateStats {
  int64_t iteration = 0;            // 1 for the first update
  int steps = 0;                    // steps in the batch
  int segments = 0;                 // episode segments in the batch
  int minibatches = 0;              // Adam steps taken
  double multiplier = 1.0;          // schedule multiplier used
  double stepsize = 0.0;            // Adam step size used
  double clip_param = 0.0;          // clip epsilon used
  double policy_loss = 0.0;         // clipped surrogate loss after the update
  double entropy_penalty = 0.0;     // -entropy_coeff * entropy
  double value_loss = 0.0;          // mean (V - R)^2 after the update
  double entropy = 0.0;             // policy entropy after the update
  double kl = 0.0;                  // mean KL(old || new), exact for the diagonal Gaussian
  double approx_kl = 0.0;           // mean (old log-prob - new log-prob)
  double clip_fraction = 0.0;       // fraction of samples with |ratio - 1| > clip
  double mean_reward = 0.0;         // mean reward per step in the batch
  double explained_variance = 0.0;  // of the acting-time values for the value targets
};

class PpoLearner final : public Policy {
 public:
  // Throws core::ConfigError listing every problem of `config`.
  explicit PpoLearner(PpoConfig config = {});

  std::string Name() const override { return "ppo"; }
  int ObservationSize() const override { return config_.observation_size; }
  int ActionSize() const override { return config_.action_size; }
  // Clipped actions: sampled while exploring, the mean otherwise.
  Matrix Act(const Matrix& observations) override;
  // 1 for the initial weights, +1 per Update().
  unsigned Version() const override { return version_; }
  // Raises the version to at least `floor` (never lowers it): a learner restored after its
  // predecessor died continues above the versions that one handed out.
  void RaiseVersionTo(unsigned floor) { version_ = std::max(version_, floor); }

  void SetExploration(bool explore) { explore_ = explore; }
  bool Exploration() const { return explore_; }

  PpoActResult ActDetailed(const Matrix& observations);
  // One observation without heap allocation. Any output pointer may be null.
  void ActSingle(const double* observation, double* raw_action, double* action, double* log_prob,
                 double* value);
  Eigen::VectorXd Values(const Matrix& observations);
  Eigen::VectorXd LogProbs(const Matrix& observations, const Matrix& raw_actions);

  // Buffers one step; returns true when the batch is full (ReadyToUpdate()).
  bool AddStep(const PpoStep& step);
  bool ReadyToUpdate() const { return buffer_.Size() >= config_.timesteps_per_batch; }
  int BufferedSteps() const { return buffer_.Size(); }
  const PpoRolloutBuffer& Buffer() const { return buffer_; }
  // Learns from every buffered step (normally exactly one batch) and clears the buffer. Throws
  // std::logic_error when nothing is buffered.
  PpoUpdateStats Update();

  // Checkpoints (magic "PURSPPO", format version 2) are self-describing: the configuration
  // (sizes, hidden layers, action bounds, every hyperparameter, seed, Adam and normaliser
  // settings), then weights, Adam state, normaliser, RNG and counters. The rollout buffer is not
  // saved: save between updates.
  void Serialize(std::ostream& out) const;
  // Restores a checkpoint into this learner. The stored observation_size, action_size and
  // hidden_sizes must equal this learner's (the message lists each that differs); the other
  // stored settings are ignored, so the learner keeps its own hyperparameters and bounds (a run
  // may resume with another schedule). Also reads format version 1 (no stored configuration).
  // Throws CheckpointFormatError naming what is wrong and leaves the learner unchanged.
  void Deserialize(std::istream& in);
  // A learner rebuilt from a checkpoint's stored configuration and state (exploration on, as a
  // freshly constructed one). Throws CheckpointFormatError for anything malformed: bad magic,
  // unsupported format version (including 1, which stores no configuration: Deserialize it into
  // a learner built with its configuration), an invalid or implausible configuration, a truncated
  // or corrupt stream.
  static std::unique_ptr<PpoLearner> Load(std::istream& in);

  const PpoConfig& Config() const { return config_; }
  const PpoNetworks& Networks() const { return nets_; }
  PpoNetworks& MutableNetworks() { return nets_; }
  const RunningMeanStd& Normalizer() const { return normalizer_; }
  const AdamF& Optimizer() const { return adam_; }
  int64_t TimestepsSoFar() const { return timesteps_so_far_; }
  int64_t Iterations() const { return iterations_; }
  double CurrentMultiplier() const {
    return PpoScheduleMultiplier(config_.schedule, timesteps_so_far_, config_.total_timesteps);
  }

 private:
  using VectorF = Eigen::VectorXf;
  using MatrixF = Eigen::MatrixXf;

  void NormalizeRows(const Matrix& observations, MatrixF& out) const;
  // Reads everything after the configuration section into copies and commits them only when the
  // whole checkpoint was read.
  void ReadState(std::istream& in);
  void CheckObservations(const Matrix& observations, const char* what) const;

  PpoConfig config_;
  PpoNetworks nets_;
  AdamF adam_;
  RunningMeanStd normalizer_;
  PpoRolloutBuffer buffer_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  bool explore_ = true;
  unsigned version_ = 1;
  int64_t timesteps_so_far_ = 0;
  int64_t iterations_ = 0;
  Eigen::VectorXd action_low_;
  Eigen::VectorXd action_high_;

  // Preallocated buffers.
  VectorF single_x_;
  MatrixF act_x_;
  MatrixF batch_x_, batch_a_, old_means_;
  VectorF old_log_probs_, advantages_f_, returns_f_, new_log_probs_;
  MatrixF mb_x_, mb_a_;
  VectorF mb_old_log_probs_, mb_adv_, mb_ret_;
  VectorF grad_;
  std::vector<int> permutation_;
};

}  // namespace pursuit::learn
