// WFNN as a hosted learner: it replays all pooled experience and trains on its own thread while
// the host acts with the published weights (seed 001 Fig. 4: training is done "when
// convenient", never blocking action selection). One implementation hosts both the plain
// learner ("wfnn", one member, its own checkpoint format) and a team of behaviours
// ("wfnn-team", wfnn_team.hpp): each member keeps its own replay buffer and debt of updates,
// and the thread pays the largest debt first.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "hosted_learners.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/learn/checkpoint_codec.hpp"
#include "pursuit/learn/wfnn.hpp"
#include "pursuit/learn/wfnn_team.hpp"

namespace pursuit::learn {

namespace {

class WfnnHostedLearner final : public HostedLearner {
 public:
  // A team of `team.members`; `plain`: the one member of "wfnn" (its names and format).
  WfnnHostedLearner(const LearnerConfigs& configs, const WfnnTeamConfig& team, bool plain)
      : plain_(plain),
        team_(team),
        replay_ratio_(configs.replay_ratio),
        min_replay_(configs.min_replay),
        debts_(team.members.size()) {
    for (size_t m = 0; m < team_.members.size(); ++m) {
      learners_.push_back(std::make_shared<WfnnLearner>(team_.members[m].wfnn));
      if (team_.members[m].name == team_.training_actor) training_actor_ = static_cast<int>(m);
    }
    counts_ = std::make_unique<MemberCounts[]>(team_.members.size());
  }

  std::string Name() const override {
    return std::string(plain_ ? kWfnnAlgorithm : kWfnnTeamAlgorithm);
  }
  LearnerSpec Spec() const override {
    if (team_.members.empty()) return {};  // an unconfigured team acts in nothing
    const WfnnConfig& c = team_.members[0].wfnn;
    return {c.state_size, c.action_low, c.action_high, c.control_period_s, {}, {}};
  }

  Matrix Act(const std::vector<StepKey>& keys, const Matrix& observations) override {
    const auto learners = Current();
    if (learners.empty()) throw std::runtime_error("wfnn-team: learner.team names no members");
    if (learners.size() == 1) {  // every row is the one member's: no split, no copy
      counts_[0].acted += static_cast<uint64_t>(observations.rows());
      return learners[0]->Act(observations, NoiseKeys(keys, {}));
    }
    const auto rows_of = RowsByMember(team_.members, observations, training_actor_);
    Matrix actions(observations.rows(), learners[0]->ActionSize());
    for (size_t m = 0; m < learners.size(); ++m) {
      if (rows_of[m].empty()) continue;
      counts_[m].acted += rows_of[m].size();
      ScatterRows(learners[m]->Act(GatherRows(observations, rows_of[m]), NoiseKeys(keys, rows_of[m])),
                  rows_of[m], actions);
    }
    return actions;
  }
  unsigned Version() const override {
    unsigned v = 0;
    for (const auto& l : Current()) v += l->Version();
    return v;
  }

  bool Receive(const ExperienceStep& s, bool deferred, double /*now_s*/) override {
    const auto learners = Current();
    if (learners.empty() || s.observation.size() != learners[0]->ObservationSize() ||
        s.action.size() != learners[0]->ActionSize() ||
        s.next_observation.size() != s.observation.size()) {
      return false;  // another robot's experience
    }
    // Without sharing, a member learns only from the steps it acted (this learner's, and by
    // the arbitration, its own).
    const bool own_steps_only = !team_.share_experience && !plain_;
    if (own_steps_only && s.behaviour != Name()) return false;
    const size_t actor = own_steps_only ? Actor(s.observation) : 0;
    for (size_t m = 0; m < learners.size(); ++m) {
      if (own_steps_only && actor != m) continue;
      double reward = s.reward;
      bool terminated = s.terminated;
      if (const RewardView& view = team_.members[m].reward_view) {
        // The member's own reward and termination (learner.wfnn.reward).
        const auto viewed = view(s.observation, s.action, s.next_observation, s.terminated);
        if (!viewed) {
          ++counts_[m].not_viewed;
          continue;
        }
        ++counts_[m].viewed;
        reward = viewed->reward;
        terminated = viewed->terminated;
      }
      if (learners[m]->Add(s.observation, s.action, reward, s.next_observation, terminated)) {
        std::lock_guard<std::mutex> lock(train_mutex_);
        const double ratio = team_.members[m].replay_ratio >= 0 ? team_.members[m].replay_ratio
                                                                : replay_ratio_;
        (deferred ? debts_[m].deferred : debts_[m].owed) += ratio;
        debts_[m].sync = deferred;
        train_cv_.notify_all();
      }
    }
    return false;  // the acting copies change by publishing, with nothing held
  }

  // Pays up to kChunk updates of the largest debt, then looks at the stop flag and the debts
  // again.
  bool Work(double max_wait_s, const std::function<bool()>& stopping) override {
    constexpr int kChunk = 64;
    int n = 0;
    size_t m = 0;
    std::shared_ptr<WfnnLearner> learner;
    {
      std::unique_lock<std::mutex> lock(train_mutex_);
      train_cv_.wait_for(lock, std::chrono::duration<double>(max_wait_s),
                         [&] { return stopping() || CanTrainAny(); });
      if (stopping() || !CanTrainAny()) return false;
      const auto learners = Current();
      for (size_t i = 0; i < learners.size(); ++i) {
        if (CanTrain(i, learners) && (learner == nullptr || debts_[i].owed > debts_[m].owed)) {
          m = i;
          learner = learners[i];
        }
      }
      n = static_cast<int>(std::min<double>(kChunk, debts_[m].owed));
    }
    const auto stats = learner->TrainSteps(n);
    counts_[m].updates += static_cast<uint64_t>(stats.updates);
    std::lock_guard<std::mutex> lock(train_mutex_);
    debts_[m].owed = std::max(0.0, debts_[m].owed - n);  // a restore may have cleared the debt
    train_cv_.notify_all();
    return false;
  }

  // Pays every debt first (a sync_replay batch's falls due now), so that a checkpoint reflects
  // every transition received, then publishes the weights.
  LearnerState Checkpoint(const CheckpointPoint& point,
                          const std::function<bool()>& stopping) override {
    {
      std::unique_lock<std::mutex> lock(train_mutex_);
      for (auto& d : debts_) {
        d.owed += d.deferred;
        d.deferred = 0.0;
      }
      train_cv_.notify_all();
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(600);
      while (!stopping() && CanTrainAny() && std::chrono::steady_clock::now() < until) {
        train_cv_.wait_for(lock, std::chrono::milliseconds(100));
      }
      // A debt left unpaid because the buffer is still below min_replay stays due at the next
      // checkpoint in a train.sync_replay run. Owed now, it would fall due the moment the next
      // batch's experience fills the buffer, and be paid while that experience is still arriving:
      // a replay sample would depend on timing, and the run would not repeat.
      const auto waited = Current();
      for (size_t m = 0; m < debts_.size(); ++m) {
        if (debts_[m].sync && static_cast<int>(waited[m]->ReplaySize()) < min_replay_) {
          debts_[m].deferred += debts_[m].owed;
          debts_[m].owed = 0.0;
        }
      }
    }
    const auto learners = Current();
    LearnerState state;
    for (const auto& l : learners) {
      l->Publish();
      state.updates += l->UpdateCount();
      state.transitions += l->ReplaySize();
      state.version += l->Version();
    }
    if (!point.barrier) state.bytes = Serialize(learners);
    return state;
  }

  LearnerState Restore(const std::string& bytes, unsigned min_version) override {
    std::vector<std::shared_ptr<WfnnLearner>> restored;
    try {
      if (plain_) {
        restored.push_back(WfnnLearner::Deserialize(bytes));
      } else {
        WfnnTeamCheckpoint team = DeserializeWfnnTeam(bytes);
        CheckSameMembers(team);
        restored = std::move(team.learners);
      }
      for (size_t m = 0; m < restored.size(); ++m) {
        restored[m]->CheckCompatible(team_.members[m].wfnn.state_size,
                                     team_.members[m].wfnn.action_size);
      }
    } catch (const std::invalid_argument& e) {  // from the parts it is made of
      throw CheckpointFormatError(e.what());
    }
    // What was restored, byte for byte, before it acts or learns.
    LearnerState state{Serialize(restored), 0, 0, 0};
    std::lock_guard<std::mutex> lock(train_mutex_);
    std::lock_guard<std::mutex> ptr_lock(learner_mutex_);
    // Versions go on above both the dead learner's (the coordinator's floor) and our own (a
    // coordinator that was restarted while this learner lived on): the first member's is raised
    // so that the sum is.
    unsigned others = 0;
    for (size_t m = 1; m < restored.size(); ++m) others += restored[m]->Version();
    unsigned current = 0;
    for (const auto& l : learners_) current += l->Version();
    const unsigned floor = std::max<unsigned>(min_version, current);
    restored[0]->RaiseVersionTo(floor > others ? floor - others : 0);
    learners_ = restored;
    for (size_t m = 0; m < restored.size(); ++m) {
      debts_[m] = {};
      counts_[m].updates = restored[m]->UpdateCount();
      state.updates += restored[m]->UpdateCount();
      state.transitions += restored[m]->ReplaySize();
      state.version += restored[m]->Version();
    }
    return state;
  }

  LearnerCounters Counters() const override {
    const auto learners = Current();
    LearnerCounters counters;
    for (size_t m = 0; m < learners.size(); ++m) {
      // The plain learner's counters keep their names; a team's carry the member's.
      const std::string p = plain_ ? "" : team_.members[m].name + "_";
      counters.push_back({p + "replay_updates", static_cast<double>(counts_[m].updates.load())});
      counters.push_back({p + "replay_size", static_cast<double>(learners[m]->ReplaySize())});
      counters.push_back({p + "policy_version", static_cast<double>(learners[m]->Version())});
      if (team_.members[m].reward_view) {
        counters.push_back({p + "not_viewed", static_cast<double>(counts_[m].not_viewed.load())});
        if (!plain_) counters.push_back({p + "viewed", static_cast<double>(counts_[m].viewed.load())});
      }
      if (!plain_) counters.push_back({p + "acted", static_cast<double>(counts_[m].acted.load())});
    }
    return counters;
  }

 private:
  struct Debt {
    double owed = 0.0;      // replay updates owed; guarded by train_mutex_
    double deferred = 0.0;  // owed for sync_replay experience, due at the next Checkpoint
    bool sync = false;      // the last transition taken was of a sync_replay batch
  };

  std::vector<std::shared_ptr<WfnnLearner>> Current() const {
    std::lock_guard<std::mutex> lock(learner_mutex_);
    return learners_;
  }
  size_t Actor(const Eigen::Ref<const Eigen::VectorXd>& observation) const {
    if (training_actor_ >= 0) return static_cast<size_t>(training_actor_);
    return ActingMember(team_.members, observation);
  }
  // Row r's noise by episode and step, for the rows `rows` (empty: all of them).
  static std::vector<WfnnLearner::NoiseKey> NoiseKeys(const std::vector<StepKey>& keys,
                                                      const std::vector<Eigen::Index>& rows) {
    std::vector<WfnnLearner::NoiseKey> noise;
    if (rows.empty()) {
      noise.reserve(keys.size());
      for (const auto& k : keys) noise.push_back({k.episode_id, k.step});
    } else {
      noise.reserve(rows.size());
      for (const auto r : rows) {
        noise.push_back({keys[static_cast<size_t>(r)].episode_id,
                         keys[static_cast<size_t>(r)].step});
      }
    }
    return noise;
  }
  std::string Serialize(const std::vector<std::shared_ptr<WfnnLearner>>& learners) const {
    return plain_ ? learners[0]->Serialize() : SerializeWfnnTeam(team_.members, learners);
  }
  void CheckSameMembers(const WfnnTeamCheckpoint& saved) const {
    std::string ours;
    std::string theirs;
    for (const auto& m : team_.members) ours += (ours.empty() ? "" : ", ") + m.name;
    for (const auto& m : saved.members) theirs += (theirs.empty() ? "" : ", ") + m.name;
    if (ours != theirs) {
      throw CheckpointFormatError("the checkpoint's team has members " + theirs +
                                  ", this learner's " + ours);
    }
  }
  // Called with train_mutex_ held.
  bool CanTrain(size_t m, const std::vector<std::shared_ptr<WfnnLearner>>& learners) const {
    return debts_[m].owed >= 1.0 && static_cast<int>(learners[m]->ReplaySize()) >= min_replay_;
  }
  bool CanTrainAny() const {
    const auto learners = Current();
    for (size_t m = 0; m < learners.size(); ++m) {
      if (CanTrain(m, learners)) return true;
    }
    return false;
  }

  const bool plain_;
  const WfnnTeamConfig team_;
  int training_actor_ = -1;  // the member acting every row in training; -1: arbitrate
  const double replay_ratio_;
  const int min_replay_;
  struct MemberCounts {
    std::atomic<uint64_t> viewed{0};      // transitions its view took
    std::atomic<uint64_t> not_viewed{0};  // and did not take
    std::atomic<uint64_t> acted{0};       // rows it answered
    std::atomic<uint64_t> updates{0};     // replay updates (read without the learner's lock)
  };
  std::unique_ptr<MemberCounts[]> counts_;  // one per member
  // One per member, shared by every env. Replaced only by a restore (under both locks); read
  // them through Current().
  std::vector<std::shared_ptr<WfnnLearner>> learners_;
  mutable std::mutex learner_mutex_;
  std::mutex train_mutex_;
  std::condition_variable train_cv_;
  std::vector<Debt> debts_;  // guarded by train_mutex_
};

// "wfnn": one member, learner.wfnn with its reward view.
WfnnTeamConfig PlainTeam(const LearnerConfigs& configs) {
  WfnnTeamConfig team;
  team.members.push_back({"wfnn", configs.wfnn, "", -1, configs.wfnn_reward_view});
  return team;
}

}  // namespace

std::unique_ptr<HostedLearner> MakeWfnnHostedLearner(const LearnerConfigs& configs) {
  return std::make_unique<WfnnHostedLearner>(configs, PlainTeam(configs), /*plain=*/true);
}

std::unique_ptr<HostedLearner> MakeWfnnTeamHostedLearner(const LearnerConfigs& configs) {
  return std::make_unique<WfnnHostedLearner>(configs, configs.wfnn_team, /*plain=*/false);
}

}  // namespace pursuit::learn
