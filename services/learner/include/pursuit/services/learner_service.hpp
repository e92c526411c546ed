#pragma once
// Learner service: hosts policies behind learn::Policy and answers, in batches, every
// Observation addressed to the "learner" actor whose behaviour it hosts. It receives all pooled
// Experience (every behaviour's), which learning policies will replay; hand-coded controllers
// only count it. Policies are built on first use, calibrated for the scenario of the env's
// EpisodeCommand. Actions are computed in the DDS callback that delivers the observations, for
// all of them at once. A learning behaviour (WFNN) adds every received transition, of any
// behaviour, to its replay buffer and trains on its own thread; checkpoints are written on
// request (topic pursuit/learner/checkpoint). PPO, on-policy, is hosted by a
// learn::PpoOnPolicyHost: it answers at most one batch of steps per policy version, holds the
// observations that arrive beyond it, pairs the streamed transitions of its own steps with what
// it recorded when acting, updates, and answers the held observations with the new version.

#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "pursuit/coord/transition_ledger.hpp"
#include "pursuit/learn/checkpoint_description.hpp"
#include "pursuit/learn/policy.hpp"
#include "pursuit/learn/ppo_on_policy.hpp"
#include "pursuit/learn/wfnn.hpp"
#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/msg/experiencePubSubTypes.h"
#include "pursuit/msg/learnerPubSubTypes.h"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/service.hpp"
#include "pursuit/transport/request_reply.hpp"
#include "pursuit/services/status_board.hpp"

namespace pursuit::services {

struct LearnerOptions {
  std::string service_id;
  std::vector<std::string> behaviours;  // hosted policies; empty: every built-in one
  LearnerSection learning;               // how the learning behaviour (WFNN) trains
  // What its checkpoints record about where they were trained (from --experiment; empty when
  // the learner was started without one).
  std::string experiment_name;
  std::string experiment_yaml;   // the experiment as run
  std::string trained_scenario;
};

class LearnerService final : public Service {
 public:
  LearnerService(transport::Participant& participant, LearnerOptions options);
  ~LearnerService() override;
  void Run() override;

 private:
  void OnCommand(msg::EpisodeCommand&& command);
  void OnObservations(std::vector<msg::Observation>&& batch);
  void ActOn(std::vector<msg::Observation>& batch);
  learn::Policy& PolicyFor(const std::string& behaviour, const std::string& calibration_key,
                           const msg::EpisodeCommand& command);
  Counters CountersNow() const;
  void OnExperience(msg::Experience&& experience);
  // Replays while updates are owed (seed 001 Fig. 4: training is done "when convenient", on its
  // own thread, never blocking action selection).
  void TrainLoop();
  msg::CheckpointReply WriteCheckpoint(const msg::CheckpointRequest& request);
  // Loads the newest valid checkpoint of the store at request.path's directory into the hosted
  // WFNN learner (weights, optimiser, scaling, replay buffer, RNGs); re-serialises it at once and
  // says whether the bytes equal the loaded ones.
  msg::CheckpointReply RestoreCheckpoint(const msg::CheckpointRequest& request);
  // The hosted WFNN learner (null when none); a restore replaces it.
  std::shared_ptr<learn::WfnnLearner> Wfnn() const;
  // PPO: acts on as many rows as the batch's quota allows, holds the rest in ppo_held_.
  void ActPpo(const std::vector<const msg::Observation*>& rows);
  // PPO: pairs streamed transitions with the recorded steps; after an update, answers the held
  // observations. Called with mutex_ held.
  void PpoOutcomes(const std::vector<msg::Transition>& transitions);
  void AfterPpoUpdate(const learn::PpoUpdateStats& stats);
  void ReleaseHeldPpo();
  void PpoWatchdog();

  std::string id_;
  std::set<std::string> behaviours_;
  // env id -> the command of the episode running there (behaviour and scenario)
  std::map<uint32_t, msg::EpisodeCommand> commands_;
  std::map<std::string, std::unique_ptr<learn::Policy>> policies_;  // by behaviour + scenario
  std::vector<msg::Observation> waiting_;  // observations that arrived before their command
  std::mutex mutex_;  // guards commands_, policies_ and waiting_ across DDS callbacks
  std::atomic<uint64_t> actions_{0};
  std::atomic<uint64_t> batches_{0};
  std::atomic<uint64_t> transitions_{0};
  std::atomic<uint64_t> experience_batches_{0};
  std::atomic<uint64_t> duplicate_transitions_{0};
  // (episode, attempt, step) of the transitions received: a second copy is counted, not used.
  coord::TransitionLedger seen_transitions_;
  std::mutex seen_mutex_;
  LearnerSection learning_;
  // Where its checkpoints were trained (experiment and scenario), for their descriptions.
  learn::CheckpointDescription origin_;
  // The learning behaviour, shared by every env. Replaced only by a restore, which holds mutex_,
  // seen_mutex_, train_mutex_ and wfnn_mutex_; read it through Wfnn() outside those.
  std::shared_ptr<learn::WfnnLearner> wfnn_;
  mutable std::mutex wfnn_mutex_;
  std::mutex train_mutex_;
  std::condition_variable train_cv_;
  double updates_owed_ = 0.0;  // guarded by train_mutex_
  // Owed for experience sent with replay_at_barrier, due at the next checkpoint request (also
  // guarded by train_mutex_).
  double deferred_owed_ = 0.0;
  std::atomic<uint64_t> updates_{0};
  std::thread trainer_;
  std::unique_ptr<learn::PpoOnPolicyHost> ppo_;  // guarded by mutex_
  std::vector<msg::Observation> ppo_held_;       // beyond the batch's quota, until the update
  std::atomic<bool> hosts_ppo_{false};  // for status: ppo_ is read under mutex_ only
  std::atomic<int64_t> ppo_iterations_{0};
  std::atomic<unsigned> ppo_version_{0};
  std::atomic<uint64_t> ppo_held_count_{0};
  std::atomic<double> ppo_last_entropy_{0.0};
  std::atomic<double> ppo_last_kl_{0.0};
  std::thread ppo_watchdog_;
  transport::Writer<msg::ActionPubSubType> actions_out_;
  transport::Reader<msg::EpisodeCommandPubSubType> command_reader_;
  transport::Reader<msg::ObservationPubSubType> observation_reader_;
  transport::Reader<msg::ExperiencePubSubType> experience_reader_;
  StatusPublisher status_;
  std::unique_ptr<
      transport::Replier<msg::CheckpointRequestPubSubType, msg::CheckpointReplyPubSubType>>
      checkpoints_;
};

}  // namespace pursuit::services
