#pragma once
// WfnnLearner: wire-fitted neural network Q-learning (seed 001 §3, seed 000 §II) as a Policy.
//
//  acting thread                         experience                 training thread
//  Act(obs) -- one forward pass of the   Add(transition) --> replay  TrainSteps(n): n times
//  acting copy, best wire + noise          (ring, any behaviour)      sample -> TdTarget ->
//         ^                                                           gradient through the
//         |  shared_ptr<const Mlp> swapped under a mutex              wire-fitter -> SGD on the
//         +--------------- every publish_every updates <------------- learner copy
//
// Seed 001 Fig. 4: choosing an action is one forward pass done in real time; computing targets
// and training are done "when convenient". Act never waits for training: it copies the current
// shared_ptr (a few instructions under a mutex that only publishes also take) and evaluates that
// snapshot, while TrainSteps updates a private learner copy of the weights.
//
// Thread-safety contract: Act, GreedyActions, Add, TrainSteps, Publish, SetExploration, Version,
// UpdateCount, ReplaySize and Serialize may be called concurrently from any threads. Concurrent
// TrainSteps calls serialise on one mutex; concurrent Act calls share the exploration RNG under a
// second one; Add takes the replay mutex, which TrainSteps holds only while copying one sampled
// transition. Serialize takes every lock (it waits for a running TrainSteps batch to finish and
// briefly blocks Act) to write one consistent state. Results are deterministic for a fixed seed
// when the calls are made in a fixed order.
//
// Checkpoint format (Serialize/Deserialize, little-endian binary, version kWfnnFormatVersion):
//   "pursuit-wfnn" | u32 format version | u64 total bytes | str algorithm "wfnn" |
//   i32 state size | i32 action size | config (every WfnnConfig field, in declaration order;
//   version 1, before optimizer and td_error_clip, is read with sgd and no clipping; version 2,
//   before double_q (u8), without double Q-learning) |
//   networks: learner, acting, target (i32 inputs, hidden, outputs, u64 count, f64 parameters) |
//   u32 acting version | str optimiser "sgd" or "adam" | u64 optimiser state count + f64s
//   (sgd: none; adam: its step count, then m and v per parameter) |
//   u64 update count | i32 updates since publish | u64 rejected transitions |
//   str train RNG, str exploration RNG (std::mt19937_64 text) | u8 exploration on |
//   replay: u64 capacity, u64 next slot, u64 size, transitions in storage order
//   (f64 obs..., f64 action..., f64 reward, f64 next obs..., u8 terminated) |
//   u64 FNV-1a hash of every preceding byte.
//   (str = u32 length + bytes; doubles are written bit for bit.)

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "pursuit/learn/adam.hpp"
#include "pursuit/learn/mlp.hpp"
#include "pursuit/learn/policy.hpp"
#include "pursuit/learn/replay_buffer.hpp"
#include "pursuit/learn/wfnn_config.hpp"
#include "pursuit/learn/wfnn_q_function.hpp"

namespace pursuit::learn {

inline constexpr std::string_view kWfnnAlgorithm = "wfnn";
inline constexpr std::string_view kWfnnMagic = "pursuit-wfnn";
inline constexpr uint32_t kWfnnFormatVersion = 3;

struct WfnnTrainStats {
  int updates = 0;         // SGD updates done (0 when the replay buffer is empty)
  double mean_loss = 0.0;  // mean 0.5 (target - Q)^2 before each update
  int skipped = 0;         // updates skipped for a non-finite loss (diverged outputs)
};

class WfnnLearner final : public Policy {
 public:
  // Throws core::ConfigError listing every problem of an invalid config.
  explicit WfnnLearner(const WfnnConfig& config = {});
  WfnnLearner(const WfnnLearner&) = delete;
  WfnnLearner& operator=(const WfnnLearner&) = delete;

  std::string Name() const override { return std::string(kWfnnAlgorithm); }
  int ObservationSize() const override { return config_.state_size; }
  int ActionSize() const override { return config_.action_size; }
  // Greedy wire of the acting copy, plus N(0, exploration_std) noise clipped to the bounds while
  // exploration is on. Throws std::invalid_argument for a column count other than the state size.
  Matrix Act(const Matrix& observations) override;
  // Which step of which episode an observation row is.
  struct NoiseKey {
    uint64_t episode_id = 0;
    uint32_t step = 0;
  };
  // As Act, but row r's noise is drawn from (seed, keys[r]) instead of one stream in call order:
  // an episode explores the same way however the requests of parallel envs interleave, which
  // makes a train.sync_replay run reproducible. Throws std::invalid_argument unless there is one
  // key per row.
  Matrix Act(const Matrix& observations, const std::vector<NoiseKey>& keys);
  // Number of publishes of the learner weights to the acting copy.
  unsigned Version() const override { return version_.load(); }
  // Raises the version to at least `floor` (never lowers it). A learner restored from a
  // checkpoint after its predecessor died continues above the last version that predecessor
  // handed out, so that versions seen by the coordinator never go backwards.
  void RaiseVersionTo(unsigned floor);

  // The acting copy's greedy actions; no exploration, no RNG use.
  Matrix GreedyActions(const Matrix& observations) const;
  void SetExploration(bool on) { exploration_.store(on); }
  bool Exploration() const { return exploration_.load(); }

  // Stores a transition of any behaviour. Throws std::invalid_argument for vectors of the wrong
  // size; returns false (and counts it) for non-finite values, which are dropped. Actions
  // outside the bounds are stored as given and clipped when used.
  bool Add(const ReplayTransition& transition);
  bool Add(const Eigen::VectorXd& observation, const Eigen::VectorXd& action, double reward,
           const Eigen::VectorXd& next_observation, bool terminated);

  // `n` updates, each on a transition drawn uniformly from the replay buffer.
  WfnnTrainStats TrainSteps(int n);
  // Publishes the learner weights now (also done every publish_every updates).
  void Publish();

  uint64_t UpdateCount() const;
  std::size_t ReplaySize() const;
  uint64_t RejectedTransitions() const;
  const WfnnConfig& Config() const { return config_; }
  const WfnnQFunction& QFunction() const { return q_; }
  // Copies, for probes and tests.
  Mlp LearnerNetwork() const;
  Mlp ActingNetwork() const;
  ReplayBuffer ReplayContents() const;

  std::string Serialize() const;
  // Throws CheckpointFormatError naming the problem: wrong magic, unsupported version, other
  // algorithm, truncated or corrupt data, invalid config.
  static std::unique_ptr<WfnnLearner> Deserialize(const std::string& bytes);
  // Throws CheckpointFormatError naming expected and found sizes when they differ.
  void CheckCompatible(int observation_size, int action_size) const;

 private:
  bool Exploring() const;
  // Adds `noise` (N(0, exploration_std)) drawn from `rng` to row r and clips it to the bounds.
  void ExploreRow(Matrix& actions, Eigen::Index r, std::mt19937_64& rng,
                  std::normal_distribution<double>& noise) const;
  void UpdateLocked(const ReplayTransition& t, WfnnTrainStats& stats);
  // SGD on `gradients`, or Adam on the same gradients flattened (MlpGradients::Flatten order).
  void StepWeightsLocked(const MlpGradients& gradients, const Eigen::VectorXd& flat_gradients);
  void PublishLocked();

  const WfnnConfig config_;
  const WfnnQFunction q_;

  // Learner side, guarded by learn_mutex_.
  mutable std::mutex learn_mutex_;
  Mlp learner_net_;
  Mlp target_net_;
  Adam adam_;  // sized to the network with optimizer adam, else empty
  std::mt19937_64 train_rng_;
  uint64_t updates_ = 0;
  int since_publish_ = 0;

  // Replay, guarded by replay_mutex_.
  mutable std::mutex replay_mutex_;
  ReplayBuffer replay_;
  uint64_t rejected_ = 0;

  // Exploration noise, guarded by act_mutex_.
  mutable std::mutex act_mutex_;
  std::mt19937_64 act_rng_;
  std::atomic<bool> exploration_{true};

  // The published acting copy, guarded by snapshot_mutex_.
  mutable std::mutex snapshot_mutex_;
  std::shared_ptr<const Mlp> acting_;
  std::atomic<unsigned> version_{0};
};

}  // namespace pursuit::learn
