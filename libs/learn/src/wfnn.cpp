#include "pursuit/learn/wfnn.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "pursuit/learn/checkpoint_codec.hpp"
#include <utility>

#include "pursuit/core/errors.hpp"
#include "pursuit/core/seeding.hpp"

namespace pursuit::learn {

namespace {

// Independent random streams derived from the config seed.
constexpr uint64_t kInitStream = 0;
constexpr uint64_t kReplayStream = 1;
constexpr uint64_t kExplorationStream = 2;

const WfnnConfig& Validated(const WfnnConfig& config) {
  auto problems = ValidateWfnnConfig(config);
  if (!problems.empty()) throw core::ConfigError(std::move(problems));
  return config;
}

bool AllFinite(const Eigen::VectorXd& v) { return v.allFinite(); }

void CheckSize(const Eigen::VectorXd& v, int expected, const char* what) {
  if (v.size() != expected) {
    throw std::invalid_argument(std::string("wfnn Add: ") + what + " has " +
                                std::to_string(v.size()) + " values, expected " +
                                std::to_string(expected));
  }
}

}  // namespace

WfnnLearner::WfnnLearner(const WfnnConfig& config)
    : config_(Validated(config)),
      q_(config_),
      train_rng_(core::EpisodeSeed(config_.seed, 0, kReplayStream)),
      replay_(static_cast<std::size_t>(config_.replay_capacity)),
      act_rng_(core::EpisodeSeed(config_.seed, 0, kExplorationStream)) {
  std::mt19937_64 init_rng(core::EpisodeSeed(config_.seed, 0, kInitStream));
  learner_net_ = q_.MakeNetwork(init_rng);
  target_net_ = learner_net_;
  if (config_.optimizer == WfnnOptimizer::kAdam) adam_ = Adam(learner_net_.ParameterCount());
  acting_ = std::make_shared<const Mlp>(learner_net_);
}

Matrix WfnnLearner::GreedyActions(const Matrix& observations) const {
  std::shared_ptr<const Mlp> net;
  {
    std::lock_guard lock(snapshot_mutex_);
    net = acting_;
  }
  return q_.GreedyActions(*net, observations);
}

void WfnnLearner::ExploreRow(Matrix& actions, Eigen::Index r, std::mt19937_64& rng,
                             std::normal_distribution<double>& noise) const {
  Eigen::VectorXd a = actions.row(r).transpose();
  for (Eigen::Index j = 0; j < a.size(); ++j) a[j] += noise(rng);
  actions.row(r) = q_.ClipToBounds(a).transpose();
}

bool WfnnLearner::Exploring() const {
  return exploration_.load() && config_.exploration_std > 0.0;
}

Matrix WfnnLearner::Act(const Matrix& observations) {
  Matrix actions = GreedyActions(observations);
  if (Exploring()) {
    std::normal_distribution<double> noise(0.0, config_.exploration_std);
    std::lock_guard lock(act_mutex_);
    for (Eigen::Index r = 0; r < actions.rows(); ++r) ExploreRow(actions, r, act_rng_, noise);
  }
  return actions;
}

Matrix WfnnLearner::Act(const Matrix& observations, const std::vector<NoiseKey>& keys) {
  if (static_cast<Eigen::Index>(keys.size()) != observations.rows()) {
    throw std::invalid_argument("wfnn Act: " + std::to_string(keys.size()) + " noise keys for " +
                                std::to_string(observations.rows()) + " observation rows");
  }
  Matrix actions = GreedyActions(observations);
  if (!Exploring()) return actions;
  for (Eigen::Index r = 0; r < actions.rows(); ++r) {
    const NoiseKey& key = keys[static_cast<size_t>(r)];
    std::mt19937_64 rng(core::EpisodeSeed(
        core::EpisodeSeed(config_.seed, key.episode_id, kExplorationStream), key.step));
    std::normal_distribution<double> noise(0.0, config_.exploration_std);
    ExploreRow(actions, r, rng, noise);
  }
  return actions;
}

bool WfnnLearner::Add(const ReplayTransition& t) {
  CheckSize(t.observation, config_.state_size, "observation");
  CheckSize(t.action, config_.action_size, "action");
  CheckSize(t.next_observation, config_.state_size, "next observation");
  std::lock_guard lock(replay_mutex_);
  if (!AllFinite(t.observation) || !AllFinite(t.action) || !std::isfinite(t.reward) ||
      !AllFinite(t.next_observation)) {
    ++rejected_;
    return false;
  }
  replay_.Add(t);
  return true;
}

bool WfnnLearner::Add(const Eigen::VectorXd& observation, const Eigen::VectorXd& action,
                      double reward, const Eigen::VectorXd& next_observation, bool terminated) {
  return Add(ReplayTransition{observation, action, reward, next_observation, terminated});
}

WfnnTrainStats WfnnLearner::TrainSteps(int n) {
  WfnnTrainStats stats;
  std::lock_guard lock(learn_mutex_);
  for (int k = 0; k < n; ++k) {
    ReplayTransition t;
    {
      std::lock_guard replay_lock(replay_mutex_);
      if (replay_.Empty()) break;
      t = replay_.Sample(train_rng_);
    }
    UpdateLocked(t, stats);  // sums the losses into stats.mean_loss
  }
  if (stats.updates > 0) stats.mean_loss /= stats.updates;
  return stats;
}

void WfnnLearner::UpdateLocked(const ReplayTransition& t, WfnnTrainStats& stats) {
  const bool use_target = config_.target_sync_every > 0;
  const Mlp& bootstrap = use_target ? target_net_ : learner_net_;
  const WfnnForward here = q_.Forward(learner_net_, t.observation);
  double next_best = 0.0;
  if (!t.terminated) {
    next_best = config_.double_q ? q_.ValueOfChoice(learner_net_, bootstrap, t.next_observation)
                                 : q_.Forward(bootstrap, t.next_observation).wires.values.maxCoeff();
  }
  double current_best = 0.0;
  if (config_.update == WfnnUpdate::kAdvantage) {
    current_best = use_target ? q_.Forward(target_net_, t.observation).wires.values.maxCoeff()
                              : here.wires.values.maxCoeff();
  }
  const double target = TdTarget(config_.update, t.reward, config_.gamma, config_.AdvantageK(),
                                 next_best, current_best, t.terminated);
  MlpGradients gradients;
  const double loss = q_.TdLoss(learner_net_, here, t.action, target, &gradients);
  const Eigen::VectorXd flat_gradients = gradients.Flatten();
  if (!std::isfinite(loss) || !flat_gradients.allFinite()) {
    ++stats.skipped;
    return;
  }
  StepWeightsLocked(gradients, flat_gradients);
  stats.mean_loss += loss;
  ++stats.updates;
  ++updates_;
  if (use_target && updates_ % static_cast<uint64_t>(config_.target_sync_every) == 0) {
    target_net_ = learner_net_;
  }
  if (++since_publish_ >= config_.publish_every) PublishLocked();
}

void WfnnLearner::StepWeightsLocked(const MlpGradients& gradients,
                                    const Eigen::VectorXd& flat_gradients) {
  if (config_.optimizer == WfnnOptimizer::kSgd) {
    learner_net_.SgdStep(gradients, config_.learning_rate);
    return;
  }
  Eigen::VectorXd parameters = learner_net_.Parameters();
  adam_.Step(parameters, flat_gradients, config_.learning_rate);
  learner_net_.SetParameters(parameters);
}

void WfnnLearner::RaiseVersionTo(unsigned floor) {
  unsigned now = version_.load();
  while (now < floor && !version_.compare_exchange_weak(now, floor)) {
  }
}

void WfnnLearner::Publish() {
  std::lock_guard lock(learn_mutex_);
  PublishLocked();
}

void WfnnLearner::PublishLocked() {
  auto fresh = std::make_shared<const Mlp>(learner_net_);  // copy outside the snapshot lock
  {
    std::lock_guard lock(snapshot_mutex_);
    acting_.swap(fresh);
    version_.fetch_add(1);
  }
  since_publish_ = 0;
  // `fresh` now holds the old snapshot; it is freed here (or by the last Act still using it).
}

uint64_t WfnnLearner::UpdateCount() const {
  std::lock_guard lock(learn_mutex_);
  return updates_;
}

std::size_t WfnnLearner::ReplaySize() const {
  std::lock_guard lock(replay_mutex_);
  return replay_.Size();
}

uint64_t WfnnLearner::RejectedTransitions() const {
  std::lock_guard lock(replay_mutex_);
  return rejected_;
}

Mlp WfnnLearner::LearnerNetwork() const {
  std::lock_guard lock(learn_mutex_);
  return learner_net_;
}

Mlp WfnnLearner::ActingNetwork() const {
  std::lock_guard lock(snapshot_mutex_);
  return *acting_;
}

ReplayBuffer WfnnLearner::ReplayContents() const {
  std::lock_guard lock(replay_mutex_);
  return replay_;
}

void WfnnLearner::CheckCompatible(int observation_size, int action_size) const {
  if (observation_size != config_.state_size || action_size != config_.action_size) {
    throw CheckpointFormatError(
        "wfnn policy expects observation size " + std::to_string(config_.state_size) +
        " and action size " + std::to_string(config_.action_size) + ", found observation size " +
        std::to_string(observation_size) + " and action size " + std::to_string(action_size));
  }
}

}  // namespace pursuit::learn
