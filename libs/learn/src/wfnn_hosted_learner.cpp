// WFNN as a hosted learner: it replays all pooled experience and trains on its own thread while
// the host acts with the published weights (seed 001 Fig. 4: training is done "when
// convenient", never blocking action selection).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>

#include "hosted_learners.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/learn/checkpoint_codec.hpp"
#include "pursuit/learn/wfnn.hpp"

namespace pursuit::learn {

namespace {

class WfnnHostedLearner final : public HostedLearner {
 public:
  explicit WfnnHostedLearner(const LearnerConfigs& configs)
      : config_(configs.wfnn),
        replay_ratio_(configs.replay_ratio),
        min_replay_(configs.min_replay),
        reward_view_(configs.wfnn_reward_view),
        learner_(std::make_shared<WfnnLearner>(configs.wfnn)) {}

  std::string Name() const override { return std::string(kWfnnAlgorithm); }
  LearnerSpec Spec() const override {
    return {config_.state_size, config_.action_low, config_.action_high, config_.control_period_s,
            {}, {}};
  }

  Matrix Act(const std::vector<StepKey>& keys, const Matrix& observations) override {
    std::vector<WfnnLearner::NoiseKey> noise;  // noise by episode and step
    noise.reserve(keys.size());
    for (const auto& k : keys) noise.push_back({k.episode_id, k.step});
    return Current()->Act(observations, noise);
  }
  unsigned Version() const override { return Current()->Version(); }

  bool Receive(const ExperienceStep& s, bool deferred, double /*now_s*/) override {
    const auto learner = Current();
    if (s.observation.size() != learner->ObservationSize() ||
        s.action.size() != learner->ActionSize() ||
        s.next_observation.size() != s.observation.size()) {
      return false;  // another robot's experience
    }
    double reward = s.reward;
    bool terminated = s.terminated;
    if (reward_view_) {  // this learner's own reward and termination (learner.wfnn.reward)
      const auto viewed = reward_view_(s.observation, s.action, s.next_observation, s.terminated);
      if (!viewed) {
        ++not_viewed_;
        return false;
      }
      reward = viewed->reward;
      terminated = viewed->terminated;
    }
    if (learner->Add(s.observation, s.action, reward, s.next_observation, terminated)) {
      std::lock_guard<std::mutex> lock(train_mutex_);
      (deferred ? deferred_owed_ : owed_) += replay_ratio_;
      train_cv_.notify_all();
    }
    return false;  // the acting copy changes by publishing, with nothing held
  }

  // Pays up to kChunk updates of the debt, then looks at the stop flag and the debt again.
  bool Work(double max_wait_s, const std::function<bool()>& stopping) override {
    constexpr int kChunk = 64;
    int n = 0;
    std::shared_ptr<WfnnLearner> learner;
    {
      std::unique_lock<std::mutex> lock(train_mutex_);
      train_cv_.wait_for(lock, std::chrono::duration<double>(max_wait_s),
                         [&] { return stopping() || CanTrain(); });
      if (stopping() || !CanTrain()) return false;
      n = static_cast<int>(std::min<double>(kChunk, owed_));
      learner = Current();
    }
    const auto stats = learner->TrainSteps(n);
    updates_ += static_cast<uint64_t>(stats.updates);
    std::lock_guard<std::mutex> lock(train_mutex_);
    owed_ = std::max(0.0, owed_ - n);  // a restore may have cleared the debt
    train_cv_.notify_all();
    return false;
  }

  // Pays the whole debt first (a sync_replay batch's falls due now), so that a checkpoint
  // reflects every transition received, then publishes the weights.
  LearnerState Checkpoint(const CheckpointPoint& point,
                          const std::function<bool()>& stopping) override {
    {
      std::unique_lock<std::mutex> lock(train_mutex_);
      owed_ += deferred_owed_;
      deferred_owed_ = 0.0;
      train_cv_.notify_all();
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(600);
      while (!stopping() && CanTrain() && std::chrono::steady_clock::now() < until) {
        train_cv_.wait_for(lock, std::chrono::milliseconds(100));
      }
    }
    const auto learner = Current();
    learner->Publish();
    LearnerState state{point.barrier ? std::string() : learner->Serialize(),
                       learner->UpdateCount(), learner->ReplaySize(), learner->Version()};
    return state;
  }

  LearnerState Restore(const std::string& bytes, unsigned min_version) override {
    std::shared_ptr<WfnnLearner> restored;
    try {
      restored = WfnnLearner::Deserialize(bytes);
      restored->CheckCompatible(config_.state_size, config_.action_size);
    } catch (const std::invalid_argument& e) {  // from the parts it is made of
      throw CheckpointFormatError(e.what());
    }
    // What was restored, byte for byte, before it acts or learns.
    LearnerState state{restored->Serialize(), restored->UpdateCount(), restored->ReplaySize(), 0};
    std::lock_guard<std::mutex> lock(train_mutex_);
    std::lock_guard<std::mutex> ptr_lock(learner_mutex_);
    // Versions go on above both the dead learner's (the coordinator's floor) and our own (a
    // coordinator that was restarted while this learner lived on).
    restored->RaiseVersionTo(std::max<unsigned>(min_version, learner_->Version()));
    learner_ = restored;
    owed_ = 0.0;
    deferred_owed_ = 0.0;
    updates_ = restored->UpdateCount();
    state.version = restored->Version();
    return state;
  }

  LearnerCounters Counters() const override {
    const auto learner = Current();
    LearnerCounters counters{{"replay_updates", static_cast<double>(updates_.load())},
            {"replay_size", static_cast<double>(learner->ReplaySize())},
            {"policy_version", static_cast<double>(learner->Version())}};
    if (reward_view_) counters.push_back({"not_viewed", static_cast<double>(not_viewed_.load())});
    return counters;
  }

 private:
  std::shared_ptr<WfnnLearner> Current() const {
    std::lock_guard<std::mutex> lock(learner_mutex_);
    return learner_;
  }
  // Called with train_mutex_ held.
  bool CanTrain() const {
    return owed_ >= 1.0 && static_cast<int>(Current()->ReplaySize()) >= min_replay_;
  }

  const WfnnConfig config_;
  const double replay_ratio_;
  const int min_replay_;
  const RewardView reward_view_;          // empty: the env's reward
  std::atomic<uint64_t> not_viewed_{0};   // transitions the view did not take
  // Shared by every env. Replaced only by a restore (under both locks); read it through
  // Current().
  std::shared_ptr<WfnnLearner> learner_;
  mutable std::mutex learner_mutex_;
  std::mutex train_mutex_;
  std::condition_variable train_cv_;
  double owed_ = 0.0;           // replay updates owed; guarded by train_mutex_
  double deferred_owed_ = 0.0;  // owed for sync_replay experience, due at the next Checkpoint
  std::atomic<uint64_t> updates_{0};
};

}  // namespace

std::unique_ptr<HostedLearner> MakeWfnnHostedLearner(const LearnerConfigs& configs) {
  return std::make_unique<WfnnHostedLearner>(configs);
}

}  // namespace pursuit::learn
