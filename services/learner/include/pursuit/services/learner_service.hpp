#pragma once
// Learner service: hosts policies and answers, in batches, every observation row on the
// "learner" actor's topic whose behaviour it hosts, with one ActionBatch per simulator. Learners (learn::HostedLearner, by name from
// learn::Learners()) are built when the service starts; hand-coded controllers on first use,
// calibrated for the scenario of the env's EpisodeCommand. Actions are computed in the DDS
// callback that delivers the observations, for all of them at once; rows beyond a learner's
// quota (an on-policy learner's batch is complete) are held until it reports an update. Every
// pooled Experience transition is handed once to every hosted learner, which decides what to do
// with it; each learner's background work runs on a thread of its own. Checkpoints are written
// and restored on request (topic pursuit/learner/checkpoint), described by
// learn::DescribeCheckpoint.
//
// What peers send is checked (sample_limits.hpp): a row is acted on only when it is the next
// step of the episode attempt its run's command started in its env, comes from that episode's
// simulator through the writer of the episode's first row and carries finite features of the
// policy's size; a transition is handed to a learner only with finite values of that learner's
// sizes. The rest is counted and dropped.

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "pursuit/coord/transition_ledger.hpp"
#include "pursuit/learn/checkpoint_description.hpp"
#include "pursuit/learn/hosted_learner.hpp"
#include "pursuit/learn/policy.hpp"
#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/msg/experiencePubSubTypes.h"
#include "pursuit/msg/learnerPubSubTypes.h"
#include "pursuit/services/action_batches.hpp"
#include "pursuit/services/attempt_history.hpp"
#include "pursuit/services/step_order.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/service.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/transport/request_reply.hpp"

namespace pursuit::services {

struct LearnerOptions {
  std::string service_id;
  std::vector<std::string> behaviours;  // hosted policies; empty: every known one
  LearnerSection learning;               // how its learners are configured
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
  // Until it has acted, learned or handled a checkpoint: its learners' state is its own.
  bool Restartable() const override;

 private:
  // A hosted learner with the rows it holds beyond its quota and the thread of its work.
  struct Hosted {
    std::unique_ptr<learn::HostedLearner> learner;
    bool on_policy = false;
    std::vector<PendingObservation> held;  // guarded by mutex_
    std::atomic<uint64_t> held_count{0};
    std::thread worker;
  };

  void OnCommand(msg::EpisodeCommand&& command);
  void OnObservations(std::vector<msg::ObservationBatch>&& batches,
                      const std::vector<transport::WriterId>& writers);
  void OnExperience(msg::Experience&& experience);
  // Called with mutex_ held. Rows `taken_in` were checked and counted in an earlier pass (held
  // rows of an on-policy learner, released).
  void ActOn(std::vector<PendingObservation>& rows, bool taken_in = false);
  void ActLearner(Hosted& hosted, const std::vector<const PendingObservation*>& rows,
                  ActionBatches& out);
  void ActPolicy(learn::Policy& policy, const std::vector<const PendingObservation*>& rows,
                 ActionBatches& out);
  void ReleaseHeld(Hosted& hosted);
  learn::Policy& PolicyFor(const std::string& behaviour, const std::string& calibration_key,
                           const msg::EpisodeCommand& command);
  void WorkLoop(Hosted& hosted);

  msg::CheckpointReply OnCheckpointRequest(const msg::CheckpointRequest& request);
  // Waits for the transitions the coordinator published, brings the learner to the point asked
  // and writes its described state with the coordinator's ledger into the store.
  msg::CheckpointReply WriteCheckpoint(const msg::CheckpointRequest& request);
  // Loads the newest valid checkpoint of the store at request.path's directory into the hosted
  // learner it belongs to; says whether re-serialising it gives the loaded bytes.
  msg::CheckpointReply RestoreCheckpoint(const msg::CheckpointRequest& request);
  Hosted& HostedFor(const std::string& behaviour, const char* doing);
  Counters CountersNow() const;

  std::string id_;
  std::set<std::string> behaviours_;
  std::map<std::string, Hosted> learners_;  // by behaviour name; fixed after construction
  // The command of the episode a run (its owner id) runs in an env, and the step it acts next.
  // Keyed by run too, so that nobody else's commands replace a run's; at most kMaxTrackedEnvs,
  // the least recently used goes first.
  struct EnvEpisode {
    msg::EpisodeCommand command;
    StepOrder rows;  // the perception writer of its first row acted on, and the next step
    uint64_t last_used = 0;
  };
  using EnvOfRun = std::pair<uint32_t, std::string>;  // env id, owner
  std::map<EnvOfRun, EnvEpisode> commands_;
  AttemptHistory attempts_;  // what commands started, to refuse stale attempts
  uint64_t tick_ = 0;
  // Whether `obs` (of `simulator_id`) is the next step of `episode`; counts it when not.
  bool NextStepOf(EnvEpisode& episode, const PendingObservation& obs);
  // Whether the row's features fit the policy (size and finite values); counts it when not.
  bool UsableFeatures(const msg::ObservationRow& row, int size);
  // Whether a learner of these sizes can take the transition (observation_size < 0: of any
  // sizes, if its values are finite and its step in range).
  static bool Fits(const msg::Transition& t, int observation_size, size_t action_size);
  std::map<std::string, std::unique_ptr<learn::Policy>> policies_;  // by behaviour + scenario
  // Observations that arrived before their command, oldest first: each waits at most
  // kMaxWaitS, at most kMaxWaiting of them (the oldest go first).
  std::vector<PendingObservation> waiting_;
  static constexpr double kMaxWaitS = 5.0;
  static constexpr size_t kMaxWaiting = 4096;
  // (episode, attempt, step) of the transitions received: a second copy is counted, not used.
  coord::TransitionLedger seen_transitions_;
  // Guards commands_, policies_, waiting_, held rows and seen_transitions_ across DDS callbacks.
  std::mutex mutex_;
  std::atomic<uint64_t> actions_{0};
  std::atomic<uint64_t> checkpoint_requests_{0};
  std::atomic<uint64_t> batches_{0};
  std::atomic<uint64_t> transitions_{0};
  std::atomic<uint64_t> experience_batches_{0};
  std::atomic<uint64_t> duplicate_transitions_{0};
  std::atomic<uint64_t> refused_commands_{0};
  std::atomic<uint64_t> out_of_order_observations_{0};
  std::atomic<uint64_t> foreign_observations_{0};
  std::atomic<uint64_t> refused_observations_{0};
  std::atomic<uint64_t> refused_batches_{0};
  std::atomic<uint64_t> refused_transitions_{0};
  std::atomic<uint64_t> refused_routes_{0};
  // Where its checkpoints were trained (experiment and scenario), for their descriptions.
  learn::CheckpointDescription origin_;
  transport::RoutedWriters<msg::ActionBatchPubSubType> actions_out_;
  // Made last in the constructor, once the learners exist, and reset first in the destructor.
  std::unique_ptr<transport::Reader<msg::EpisodeCommandPubSubType>> command_reader_;
  std::unique_ptr<transport::Reader<msg::ObservationBatchPubSubType>> observation_reader_;
  std::unique_ptr<transport::Reader<msg::ExperiencePubSubType>> experience_reader_;
  std::unique_ptr<StatusPublisher> status_;
  std::unique_ptr<
      transport::Replier<msg::CheckpointRequestPubSubType, msg::CheckpointReplyPubSubType>>
      checkpoints_;
};

}  // namespace pursuit::services
