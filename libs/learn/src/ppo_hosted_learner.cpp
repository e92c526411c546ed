// PPO as a hosted learner: exactly on-policy batches through a PpoOnPolicyHost (it answers one
// batch of steps per version, the host holds the rows beyond it), and a snapshot of the learner
// right after each update, so that a checkpoint of "the learner after update k" can be written
// when the coordinator has the ledger of that batch boundary, while the next batch already acts.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "hosted_learners.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/learn/ppo_on_policy.hpp"

namespace pursuit::learn {

namespace {

// Outcomes that never come (an attempt abandoned after a fault) must not stall learning.
constexpr double kOutcomeTimeoutS = 5.0;
// Snapshots kept: a checkpoint is asked for within a batch of its boundary.
constexpr size_t kSnapshotsKept = 4;
// How long a checkpoint waits for the update it asks for.
constexpr double kUpdateWaitS = 60.0;

class PpoHostedLearner final : public HostedLearner {
 public:
  explicit PpoHostedLearner(const LearnerConfigs& configs)
      : config_(configs.ppo), iterations_(configs.ppo_iterations) {
    host_ = std::make_unique<PpoOnPolicyHost>(std::make_unique<PpoLearner>(config_), iterations_);
    version_ = host_->Learner().Version();
  }

  std::string Name() const override { return "ppo"; }
  LearnerSpec Spec() const override {
    return {config_.observation_size, config_.action_low, config_.action_high, 0.0, {}, {}};
  }

  size_t Quota() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<size_t>(std::max(0, host_->Quota()));
  }
  Matrix Act(const std::vector<StepKey>& keys, const Matrix& observations) override {
    std::lock_guard<std::mutex> lock(mutex_);
    return host_->Act(keys, observations);
  }
  unsigned Version() const override { return version_.load(); }

  bool Receive(const ExperienceStep& s, bool /*deferred*/, double now_s) override {
    if (s.behaviour != Name() || s.next_observation.size() != config_.observation_size) {
      return false;  // on-policy: only the steps it acted itself
    }
    std::lock_guard<std::mutex> lock(mutex_);
    const auto stats = host_->AddOutcome(s.key, s.reward, s.terminated, s.truncated,
                                         s.next_observation, now_s);
    if (!stats) return false;
    AfterUpdate(*stats);
    return true;
  }

  bool Work(double max_wait_s, const std::function<bool()>& stopping) override {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(max_wait_s);
    while (!stopping() && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    const auto stats = host_->Expire(core::MonotonicSeconds(), kOutcomeTimeoutS);
    if (stats) {
      core::Logger("learner")->warn("ppo: outcomes of {} step(s) never came; updated with {}",
                                    host_->Counters().abandoned_steps, stats->steps);
      AfterUpdate(*stats);
      return true;
    }
    PublishCounters(nullptr);  // an expired batch with nothing to learn from counts too
    return host_->Quota() > 0;  // and starts again
  }

  LearnerState Checkpoint(const CheckpointPoint& point,
                          const std::function<bool()>& stopping) override {
    const double until = Now() + (point.at_update > 0 ? kUpdateWaitS : 30.0);
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (point.at_update == 0 && (host_->Done() || point.barrier)) return StateNow();
        if (point.at_update > 0 &&
            static_cast<uint64_t>(host_->Learner().Iterations()) >= point.at_update) {
          return SnapshotAt(point.at_update);
        }
        if (stopping() || Now() >= until) {
          if (point.at_update == 0) return StateNow();  // the run stopped before its last update
          throw std::runtime_error("ppo has done " +
                                   std::to_string(host_->Learner().Iterations()) +
                                   " updates, not the " + std::to_string(point.at_update) +
                                   " the checkpoint asks for");
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  LearnerState Restore(const std::string& bytes, unsigned min_version) override {
    // What was loaded, re-serialised before it acts or learns: the checkpoint's own
    // configuration with its state.
    std::istringstream stored(bytes);
    std::ostringstream again;
    PpoLearner::Load(stored)->Serialize(again);  // CheckpointFormatError naming what is wrong
    // It acts and learns with the run's configuration (a resumed run may lengthen its schedule,
    // ppo.iterations) and the checkpoint's state.
    auto learner = std::make_unique<PpoLearner>(config_);
    std::istringstream in(bytes);
    learner->Deserialize(in);
    std::lock_guard<std::mutex> lock(mutex_);
    learner->RaiseVersionTo(std::max<unsigned>(min_version, host_->Learner().Version()));
    host_ = std::make_unique<PpoOnPolicyHost>(std::move(learner), iterations_);
    snapshots_.clear();
    PublishCounters(nullptr);
    LearnerState state = StateNow();
    state.bytes = again.str();
    return state;
  }

  LearnerCounters Counters() const override {
    return {{"ppo_iterations", static_cast<double>(iterations_done_.load())},
            {"ppo_version", static_cast<double>(version_.load())},
            {"ppo_entropy", last_entropy_.load()},
            {"ppo_kl", last_kl_.load()},
            {"ppo_abandoned_steps", static_cast<double>(abandoned_steps_.load())},
            {"ppo_expired_updates", static_cast<double>(expired_updates_.load())}};
  }

 private:
  static double Now() { return core::MonotonicSeconds(); }
  // Called with mutex_ held.
  void AfterUpdate(const PpoUpdateStats& stats) {
    PublishCounters(&stats);
    core::Logger("learner")->debug(
        "ppo iteration {}: {} steps, {} segments, entropy {:.3f}, kl {:.4f}, value loss {:.4f}",
        stats.iteration, stats.steps, stats.segments, stats.entropy, stats.kl, stats.value_loss);
    snapshots_[static_cast<uint64_t>(stats.iteration)] = StateNow();
    while (snapshots_.size() > kSnapshotsKept) snapshots_.erase(snapshots_.begin());
  }
  void PublishCounters(const PpoUpdateStats* stats) {
    iterations_done_ = host_->Learner().Iterations();
    version_ = host_->Learner().Version();
    abandoned_steps_ = host_->Counters().abandoned_steps;
    expired_updates_ = host_->Counters().expired_updates;
    if (stats != nullptr) {
      last_entropy_ = stats->entropy;
      last_kl_ = stats->kl;
    }
  }
  // Called with mutex_ held.
  LearnerState StateNow() const {
    std::ostringstream bytes;
    host_->Learner().Serialize(bytes);
    return {bytes.str(), static_cast<uint64_t>(host_->Learner().Iterations()),
            static_cast<uint64_t>(host_->Learner().TimestepsSoFar()), host_->Learner().Version()};
  }
  LearnerState SnapshotAt(uint64_t update) const {
    const auto it = snapshots_.find(update);
    if (it == snapshots_.end()) {
      throw std::runtime_error("ppo has no snapshot of update " + std::to_string(update) +
                               " (it keeps the last " + std::to_string(kSnapshotsKept) +
                               "; it is at update " +
                               std::to_string(host_->Learner().Iterations()) + ")");
    }
    return it->second;
  }

  const PpoConfig config_;
  const int64_t iterations_;
  mutable std::mutex mutex_;  // guards host_ and snapshots_
  std::unique_ptr<PpoOnPolicyHost> host_;
  std::map<uint64_t, LearnerState> snapshots_;  // by update number, right after it
  std::atomic<int64_t> iterations_done_{0};
  std::atomic<unsigned> version_{0};
  std::atomic<double> last_entropy_{0.0};
  std::atomic<double> last_kl_{0.0};
  // Since the last restore: steps acted whose outcome never came, and the partial updates.
  std::atomic<int64_t> abandoned_steps_{0};
  std::atomic<int64_t> expired_updates_{0};
};

}  // namespace

std::unique_ptr<HostedLearner> MakePpoHostedLearner(const LearnerConfigs& configs) {
  return std::make_unique<PpoHostedLearner>(configs);
}

}  // namespace pursuit::learn
