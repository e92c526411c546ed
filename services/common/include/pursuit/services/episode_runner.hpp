#pragma once
// Runs a list of episodes on every simulator slot it discovers on the domain and hands back each
// finished episode with its transitions. Used by the coordinator (training episodes, acted on by
// learners) and by the evaluator (evaluation episodes, acted on by itself).
//
//   EpisodeCommand --> simulator slot; the episode's observation rows (each with the reward and
//   executed action of the step before it) come back here on the actor's topic and are joined by
//   coord::TransitionAssembler; the scheduler's lease on the episode is renewed by every row, and
//   an episode whose lease expires (dead or hung simulator) is re-run with the next attempt
//   number; rows of the old attempt are dropped. The reader of the actor's topic lives as long as
//   the runner: a reader created per run joins a busy topic late (DESIGN.md §4), and between runs
//   the topic carries nothing but this actor's rows, which are dropped.
//
// Anybody can write to the actor's topic (sample_limits.hpp): a row is taken only when it is
// the next step of an attempt this run has open, from the writer of the attempt's first row,
// with finite values and the sizes of the attempt's scenario; the others are counted (stale, duplicate, refused) and dropped before
// the actor or the assembler sees them. At most kMaxQueuedBatches wait for the run's loop.

#include <atomic>
#include <functional>
#include <map>
#include <optional>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <deque>
#include <vector>

#include "pursuit/coord/episode_scheduler.hpp"
#include "pursuit/coord/transition_assembler.hpp"
#include "pursuit/core/blocking_queue.hpp"
#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/services/status_board.hpp"
#include "pursuit/transport/reader.hpp"

namespace pursuit::services {

struct RunnerOptions {
  std::string actor;       // who answers observations: topics::kLearnerActor or a service id
  double lease_s = 15.0;
  double timeout_s = 0.0;  // give up after this long without progress (0: 4 leases)
  // Weight versions handed out before this runner (a run continued after its learner died):
  // an action of this run's episodes with a lower version counts as a version regression.
  unsigned version_floor = 0;
};

struct RunnerCounters {
  uint64_t committed = 0;
  uint64_t failed = 0;
  uint64_t retried = 0;
  uint64_t benched = 0;  // times a live simulator whose attempts stalled was benched
  uint64_t duplicates = 0;
  uint64_t stale = 0;
  unsigned max_policy_version = 0;  // highest policy_version in this run's actions
  uint64_t version_regressions = 0;  // actions with a version below one seen before
  uint64_t refused = 0;   // rows out of step order, with NaN/inf or with features of other sizes
};

// Optional extras of a run: streaming transitions (on-policy learners) and an early end.
struct RunHooks {
  // Called with every transition as soon as it is complete (see TransitionAssembler streaming).
  std::function<void(std::vector<coord::Transition>&&)> on_transitions;
  // Checked at every turn of the run's loop (after each batch of samples, and every 50 ms while
  // none come): true ends the run; episodes still running are stopped (EpisodeCommand with
  // stop = true) and not reported.
  std::function<bool()> enough;
  // Called on the run's thread with the observation batches of the run's actor as they come,
  // before they are joined: the evaluator acts on them.
  std::function<void(const std::deque<msg::ObservationBatch>&)> on_observations;
};

class EpisodeRunner {
 public:
  using OnEpisode = std::function<void(coord::CompletedEpisode&&)>;

  EpisodeRunner(transport::Participant& participant, const PeerDirectory& peers,
                RunnerOptions options);
  ~EpisodeRunner();

  // Blocks until every episode finished (committed or failed), `stop` is set, or no progress
  // was made for the timeout (throws std::runtime_error then).
  void Run(const std::vector<coord::EpisodeSpec>& episodes, const OnEpisode& on_episode,
           const std::atomic<bool>& stop, const RunHooks& hooks = {});

  const RunnerCounters& Counters() const { return counters_; }
  // For status heartbeats, from any thread: rows refused (see RunnerCounters::refused) and
  // batches dropped because the run's queue was full, since this runner was made.
  uint64_t RefusedRows() const { return refused_rows_; }
  uint64_t DroppedBatches() const { return dropped_batches_; }

 private:
  // Waits (up to 3 s) until every simulator and learner on the domain reads the commands and, for
  // the learner's observations, this runner reads every perception's.
  void WaitForMatches();
  // Adds slots of new simulators and re-queues the episodes of simulators that went away.
  void RefreshSimulators(coord::EpisodeScheduler& scheduler);
  // The parts of one Run's loop: assign free slots and expire leases; apply one sample; hand
  // streamed transitions and finished episodes to the caller.
  struct RunState;
  void Schedule(RunState& state, double now);
  // An observation batch with who wrote it.
  struct Sourced {
    msg::ObservationBatch batch;
    transport::WriterId writer = 0;
  };
  void OnBatch(msg::ObservationBatch&& batch, transport::WriterId writer);
  // Keeps the rows of `batch` that this run takes (see the top of this file).
  void Admit(RunState& state, Sourced& batch);
  bool Admissible(RunState& state, const msg::ObservationRow& row, transport::WriterId writer);
  // Gives up the open attempt `key` now and queues its episode again as a new attempt: the
  // simulator is told to stop it, its rows so far are dropped. The given-up assignment, or none
  // where the attempt is no longer open.
  std::optional<coord::Assignment> RerunNow(RunState& state, const coord::EpisodeKey& key);
  // Re-runs, as new attempts, the open attempts whose start never reached this runner.
  void RestartLostStarts(RunState& state);
  // Re-runs at once the open attempts whose rows came from a perception writer that is no longer
  // matched (the perception stopped, crashed, or was made again on a new participant): rows are
  // taken from an attempt's first writer only, so each would otherwise wait out its lease.
  void RestartAttemptsOfLostWriters(RunState& state);
  // The observation and action sizes of the spec's scenario (-1, -1 where it cannot be built).
  std::pair<int, int> SizesOf(const coord::EpisodeSpec& spec);
  void Apply(RunState& state, const msg::ObservationRow& row, double t);
  void HandOver(RunState& state, const OnEpisode& on_episode, const RunHooks& hooks);
  void Dispatch(const coord::Assignment& a, bool stop = false);

  // A name no other run has, put into the commands of its episodes; their rows carry it back.
  static std::string NewOwnerId();

  const PeerDirectory& peers_;
  RunnerOptions options_;
  RunnerCounters counters_;
  std::string owner_;  // the current run's
  uint64_t foreign_rows_ = 0;
  std::map<std::string, std::pair<int, int>> scenario_sizes_;  // by scenario and overrides
  uint64_t stale_rows_ = 0;
  uint64_t repeated_rows_ = 0;
  std::atomic<uint64_t> refused_rows_{0};
  std::atomic<uint64_t> dropped_batches_{0};
  std::mutex owner_mutex_;
  std::string queued_owner_;  // owner_, for the DDS callback
  std::set<std::string> known_simulators_;
  std::vector<coord::EpisodeKey> lost_attempts_;
  uint64_t unmatches_seen_ = 0;  // observations_.Unmatches() when last looked at
  static constexpr double kLostWriterRescanS = 1.0;
  double rescan_until_s_ = 0.0;  // open attempts are checked for lost writers until then
  core::BlockingQueue<Sourced> events_;
  std::atomic<bool> running_{false};
  transport::Writer<msg::EpisodeCommandPubSubType> commands_;
  transport::Reader<msg::ObservationBatchPubSubType> observations_;
};

}  // namespace pursuit::services
