#include "pursuit/services/episode_runner.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <thread>
#include <stdexcept>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/sample_limits.hpp"
#include "pursuit/services/step_order.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

using transport::Purpose;

namespace {
// The learner answers its own route, so the coordinator's runner only watches: it reads the
// learner's rows from perception's gathered copy (watch_batches.hpp). Another actor (an
// evaluator) acts on the rows its runner reads, from its own route, at once.
std::string RowsTopicOf(const std::string& actor) {
  return actor == topics::kLearnerActor ? topics::WatchTopic(actor)
                                        : topics::ObservationTopic(actor);
}
}  // namespace

EpisodeRunner::EpisodeRunner(transport::Participant& participant, const PeerDirectory& peers,
                             RunnerOptions options)
    : peers_(peers),
      options_(std::move(options)),
      counters_{.max_policy_version = options_.version_floor},
      commands_(participant, topics::kEpisodeCommand, Purpose::kControl),
      observations_(participant, RowsTopicOf(options_.actor), Purpose::kRouted,
                    [this](std::vector<msg::ObservationBatch>&& batches,
                           std::vector<transport::WriterId>&& writers) {
                      for (size_t i = 0; i < batches.size(); ++i) {
                        OnBatch(std::move(batches[i]), writers[i]);
                      }
                    }) {}

EpisodeRunner::~EpisodeRunner() = default;

void EpisodeRunner::OnBatch(msg::ObservationBatch&& batch, transport::WriterId writer) {
  if (!running_) return;
  {
    // Only batches with rows of the current run are queued: the topic carries anybody's.
    std::lock_guard<std::mutex> lock(owner_mutex_);
    bool ours = false;
    for (const auto& row : batch.rows()) ours = ours || row.owner() == queued_owner_;
    if (!ours) return;
  }
  if (events_.Size() >= kMaxQueuedBatches) {
    ++dropped_batches_;  // a flood: the run's own rows come again as its episodes are re-run
    return;
  }
  events_.Push({std::move(batch), writer});
}

std::string EpisodeRunner::NewOwnerId() {
  static std::atomic<uint64_t> runners{0};
  return MakeServiceId("runner", std::to_string(runners++));
}

void EpisodeRunner::WaitForMatches() {
  // Commands are volatile: a simulator whose reader has not matched the command writer yet
  // misses the command, and its episode waits out its lease. Simulators and learners read them.
  const size_t readers = peers_.Live("simulator").size() + peers_.Live("learner").size();
  // The learner's observations drive its episodes whether or not this runner reads them yet:
  // a reader matched after the writer's history (kBatchDepth batches) moved on never sees the
  // first steps of the run's first episodes, which are then re-run and the steps the learner
  // acted on lost. Every perception makes its writer of that route's copy for this runner
  // (topics::WatchTopic) at start-up.
  const size_t writers =
      options_.actor == topics::kLearnerActor ? peers_.Live("perception").size() : 0;
  const auto matched = [&] {
    return static_cast<size_t>(commands_.MatchedReaders()) >= readers &&
           static_cast<size_t>(observations_.MatchedWriters()) >= writers;
  };
  if (matched()) return;
  const double until = core::MonotonicSeconds() + 3.0;
  while (core::MonotonicSeconds() < until && !matched()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Matching is not symmetric in time: a reader may match this writer a little after the writer
  // matched it, and a sample written in between is lost to it.
  constexpr int kReaderMatchGraceMs = 250;
  std::this_thread::sleep_for(std::chrono::milliseconds(kReaderMatchGraceMs));
}

void EpisodeRunner::RefreshSimulators(coord::EpisodeScheduler& scheduler) {
  std::set<std::string> live;
  for (const auto& s : peers_.Live("simulator")) {
    live.insert(s.service_id());
    scheduler.AddSimulator(s.service_id(), s.slots());
  }
  for (auto it = known_simulators_.begin(); it != known_simulators_.end();) {
    if (live.count(*it) != 0) {
      ++it;
      continue;
    }
    const auto lost_here = scheduler.RemoveSimulator(*it);
    core::Logger("runner")->warn("simulator {} is gone; {} episode(s) of it run elsewhere", *it,
                                 lost_here.size());
    for (const auto& lost : lost_here) {
      core::Logger("runner")->info("episode {} attempt {} of {} runs again", lost.spec.episode_id,
                                   lost.attempt, *it);
      lost_attempts_.push_back({lost.spec.episode_id, lost.attempt});
      ++counters_.retried;
    }
    it = known_simulators_.erase(it);
  }
  known_simulators_.insert(live.begin(), live.end());
}

void EpisodeRunner::Dispatch(const coord::Assignment& a, bool stop) {
  msg::EpisodeCommand c;
  c.env_id(a.env_id);
  c.simulator_id(a.simulator_id);
  c.slot(a.slot);
  c.episode_id(a.spec.episode_id);
  c.attempt(a.attempt);
  c.seed(a.spec.seed);
  c.scenario(a.spec.scenario);
  c.scenario_yaml(a.spec.scenario_yaml);
  c.behaviour(a.spec.behaviour);
  c.actor(options_.actor);
  c.owner(owner_);
  c.record_image(a.spec.record_images);
  c.stop(stop);
  commands_.Write(c);
}

// One Run's state: the scheduler's leases, the assembler's open episodes, and the open attempts.
struct EpisodeRunner::RunState {
  explicit RunState(double lease_s) : scheduler(lease_s) {}
  // The attempt is over here (finished, lost or expired).
  void Close(const coord::EpisodeKey& key) {
    env_of.erase(key);
    running.erase(key);
    rows.erase(key);
  }
  // What the rows of an open attempt must be: the step of the next, the sizes of their features
  // and of the actions in their step results (-1: not known, the scenario could not be built).
  struct RowsSoFar {
    StepOrder order;  // the next step, and the perception writer of its first row
    int features = -1;
    int action = -1;
  };
  coord::EpisodeScheduler scheduler;
  coord::TransitionAssembler assembler;
  std::map<coord::EpisodeKey, coord::Assignment> running;  // open attempts, to stop them
  std::map<coord::EpisodeKey, uint32_t> env_of;             // open attempt -> env id
  std::map<coord::EpisodeKey, RowsSoFar> rows;
  // Open attempts whose first row seen was a later step: the start never reached this runner.
  std::set<coord::EpisodeKey> lost_starts;
};

void EpisodeRunner::Run(const std::vector<coord::EpisodeSpec>& episodes,
                        const OnEpisode& on_episode, const std::atomic<bool>& stop,
                        const RunHooks& hooks) {
  auto log = core::Logger("runner");
  // Rows are queued only while a run is on: those that come between runs are of episodes no
  // longer open.
  WaitForMatches();
  // A new owner per run: rows of an earlier run's episodes (a run restarted after its learner was
  // lost reuses episode ids and attempt numbers) are stale here and to a learner that gets them
  // late, from its topic's history.
  owner_ = NewOwnerId();
  {
    std::lock_guard<std::mutex> lock(owner_mutex_);
    queued_owner_ = owner_;
  }
  events_.Drain();
  running_ = true;
  struct NotRunning {
    std::atomic<bool>& flag;
    ~NotRunning() { flag = false; }
  } not_running{running_};
  RunState state(options_.lease_s);
  state.assembler.SetStreaming(static_cast<bool>(hooks.on_transitions));
  for (const auto& e : episodes) state.scheduler.Enqueue(e);
  const double timeout = options_.timeout_s > 0 ? options_.timeout_s : 4.0 * options_.lease_s;
  double last_progress = core::MonotonicSeconds();

  while (!state.scheduler.Idle() && !stop) {
    if (hooks.enough && hooks.enough()) {
      for (const auto& [key, assignment] : state.running) Dispatch(assignment, true);
      log->info("run ends early: {} episode(s) still running were stopped", state.running.size());
      break;
    }
    Schedule(state, core::MonotonicSeconds());
    auto first = events_.Pop(std::chrono::milliseconds(50));
    if (!first) {
      if (core::MonotonicSeconds() - last_progress > timeout) {
        throw std::runtime_error(
            "no progress for " + std::to_string(static_cast<int>(timeout)) + " s with " +
            std::to_string(state.scheduler.InFlight()) + " episode(s) running on " +
            std::to_string(state.scheduler.Slots()) +
            " simulator slot(s); is every service (simulator, perception, learner) up?");
      }
      continue;
    }
    std::deque<Sourced> sourced = events_.Drain();
    sourced.push_front(std::move(*first));
    std::deque<msg::ObservationBatch> batches;
    for (auto& b : sourced) {
      Admit(state, b);
      batches.push_back(std::move(b.batch));
    }
    RestartLostStarts(state);
    if (hooks.on_observations) hooks.on_observations(batches);
    const double t = core::MonotonicSeconds();
    last_progress = t;
    for (const auto& b : batches) {
      for (const auto& row : b.rows()) Apply(state, row, t);
    }
    HandOver(state, on_episode, hooks);
  }
  counters_.duplicates = state.assembler.Duplicates() + repeated_rows_;
  counters_.stale = state.assembler.Stale() + foreign_rows_ + stale_rows_;
  counters_.refused = refused_rows_;
}

void EpisodeRunner::Schedule(RunState& state, double now) {
  RefreshSimulators(state.scheduler);
  RestartAttemptsOfLostWriters(state);
  for (const auto& key : lost_attempts_) {
    state.assembler.Abandon(key);
    state.Close(key);
  }
  lost_attempts_.clear();
  for (const auto& a : state.scheduler.Assign(now)) {
    const coord::EpisodeKey key{a.spec.episode_id, a.attempt};
    state.assembler.Expect(key, a.env_id);
    state.env_of[key] = a.env_id;
    const auto [features, action] = SizesOf(a.spec);
    state.rows[key] = {StepOrder(), features, action};
    state.running[key] = a;
    Dispatch(a);
  }
  for (const auto& a : state.scheduler.ExpireLeases(now)) {
    const coord::EpisodeKey key{a.spec.episode_id, a.attempt};
    core::Logger("runner")->warn(
        "episode {} attempt {} on {} slot {}: no sample for {:.1f} s, re-running it",
        key.episode_id, key.attempt, a.simulator_id, a.slot, options_.lease_s);
    // A simulator that was only slow frees the slot (it would otherwise keep it waiting for an
    // action that never comes, and hold the resets of its other slots for their full 20 ms).
    Dispatch(a, true);
    state.assembler.Abandon(key);
    state.Close(key);
    ++counters_.retried;
  }
  for (const auto& simulator : state.scheduler.TakeBenched()) {
    core::Logger("runner")->warn(
        "simulator {} is alive but its last attempts stalled: it takes no episode for {:.0f} s "
        "while another simulator can (are its frames and actions matched over DDS?)",
        simulator, coord::EpisodeScheduler::kBenchLeases * options_.lease_s);
    ++counters_.benched;
  }
  if (state.scheduler.StalledEverywhere()) {
    throw std::runtime_error(
        std::to_string(state.scheduler.ExpiredSinceFinish()) +
        " attempts in a row stalled on every one of " + std::to_string(state.scheduler.Slots()) +
        " simulator slot(s) with no episode finished; are perception and the learner matched "
        "with the simulators over DDS (pursuit status)?");
  }
}

std::pair<int, int> EpisodeRunner::SizesOf(const coord::EpisodeSpec& spec) {
  const std::string key = spec.scenario + "\n" + spec.scenario_yaml;
  auto it = scenario_sizes_.find(key);
  if (it == scenario_sizes_.end()) {
    std::pair<int, int> found{-1, -1};
    try {
      const auto scenario = robots::Robots().Build(spec.scenario, spec.scenario_yaml, "episode");
      found = {scenario->Observation().size, scenario->Action().Size()};
    } catch (const std::exception&) {  // the simulator says why, in the episode's last row
    }
    it = scenario_sizes_.emplace(key, found).first;
  }
  return it->second;
}

bool EpisodeRunner::Admissible(RunState& state, const msg::ObservationRow& row,
                               transport::WriterId writer) {
  if (row.owner() != owner_) {  // another runner's episode (e.g. one before this process)
    ++foreign_rows_;
    return false;
  }
  auto open = state.rows.find(KeyOf(row));
  if (open == state.rows.end()) {  // an attempt not running: given up, finished, or unknown
    ++stale_rows_;
    return false;
  }
  RunState::RowsSoFar& so_far = open->second;
  const msg::StepResult& result = row.result();
  // The rows of an attempt come in step order, one per step; a scenario that could not start
  // ends its attempt with a row of step 1.
  const bool start_failed = so_far.order.NothingTaken() && row.step() == 1 && result.present() &&
                            result.status() != 0 && !row.has_features();
  if (so_far.order.IsRepeat(row.step())) {
    ++repeated_rows_;
    return false;
  }
  const bool sizes_ok =
      (!row.has_features() || so_far.features < 0 ||
       static_cast<int>(row.features().size()) == so_far.features) &&
      (!result.present() || result.status() != 0 || so_far.action < 0 ||
       static_cast<int>(result.action().size()) == so_far.action);
  const bool finite = AllFinite(row.features()) && std::isfinite(result.reward()) &&
                      AllFinite(result.action());
  // An attempt's rows come from one writer: the perception that sent its first.
  const bool same_writer = so_far.order.FromItsWriter(writer);
  if (so_far.order.NothingTaken() && row.step() > 0 && !start_failed && sizes_ok && finite &&
      same_writer) {
    // The attempt's first rows went to the other readers but not to this one (its reader matched
    // the observation writer after they were sent). Every later row would be refused until the
    // lease ran out; the attempt is re-run at once instead.
    if (state.lost_starts.insert(KeyOf(row)).second) {
      core::Logger("runner")->warn(
          "episode {} attempt {}: its first row seen here was step {}; the start was lost on the "
          "way, re-running it now",
          row.episode_id(), row.attempt(), row.step());
    }
    return false;
  }
  if ((!so_far.order.IsNext(row.step()) && !start_failed) || !sizes_ok || !finite ||
      !same_writer) {
    if (LogThisRefusal(++refused_rows_)) {
      core::Logger("runner")->warn(
          "refusing a row of episode {} attempt {}: step {} (expected {}), {} feature(s) "
          "(expected {}), {} action value(s) (expected {}){}{}",
          row.episode_id(), row.attempt(), row.step(), so_far.order.Next(), row.features().size(),
          so_far.features, result.action().size(), so_far.action,
          finite ? "" : ", NaN/inf values", same_writer ? "" : ", from another writer");
    }
    return false;
  }
  so_far.order.Take(row.step(), writer);
  return true;
}

std::optional<coord::Assignment> EpisodeRunner::RerunNow(RunState& state,
                                                          const coord::EpisodeKey& key) {
  const auto env = state.env_of.find(key);
  if (env == state.env_of.end()) return std::nullopt;
  auto given_up = state.scheduler.Restart(env->second, key);
  if (!given_up) return std::nullopt;
  Dispatch(*given_up, true);  // the simulator stops it and frees the slot
  state.assembler.Abandon(key);
  state.Close(key);
  ++counters_.retried;
  return given_up;
}

void EpisodeRunner::RestartLostStarts(RunState& state) {
  for (const auto& key : state.lost_starts) RerunNow(state, key);
  state.lost_starts.clear();
}

void EpisodeRunner::RestartAttemptsOfLostWriters(RunState& state) {
  const uint64_t unmatches = observations_.Unmatches();
  const double now = core::MonotonicSeconds();
  if (unmatches != unmatches_seen_) {
    unmatches_seen_ = unmatches;
    // Rows the writer sent just before it left can still be queued here, not yet taken: an
    // attempt they start is of that writer too, so the attempts are looked at again for a while.
    rescan_until_s_ = now + kLostWriterRescanS;
  } else if (now >= rescan_until_s_) {
    return;
  }
  std::vector<coord::EpisodeKey> lost;
  for (const auto& [key, rows] : state.rows) {
    const transport::WriterId writer = rows.order.Writer();
    if (writer != 0 && !observations_.Matched(writer)) lost.push_back(key);
  }
  for (const auto& key : lost) {
    const auto given_up = RerunNow(state, key);
    if (!given_up) continue;
    core::Logger("runner")->warn(
        "episode {} attempt {} on {}: the perception that carried its rows left the domain; "
        "running it again",
        key.episode_id, key.attempt, given_up->simulator_id);
  }
}

void EpisodeRunner::Admit(RunState& state, Sourced& sourced) {
  auto& rows = sourced.batch.rows();
  rows.erase(std::remove_if(rows.begin(), rows.end(),
                            [&](const msg::ObservationRow& row) {
                              return !Admissible(state, row, sourced.writer);
                            }),
             rows.end());
}

void EpisodeRunner::Apply(RunState& state, const msg::ObservationRow& row, double t) {
  const coord::EpisodeKey key = KeyOf(row);
  auto env = state.env_of.find(key);
  if (env != state.env_of.end()) state.scheduler.Touch(env->second, key, t);
  // The step that led to this row: its executed action (unless it failed) and its outcome.
  const msg::StepResult& result = row.result();
  if (result.present()) {
    if (result.status() == 0) {
      if (env != state.env_of.end()) {  // an action of this run's open episodes
        if (result.policy_version() < counters_.max_policy_version) {
          ++counters_.version_regressions;
        } else {
          counters_.max_policy_version = result.policy_version();
        }
      }
      state.assembler.AddAction(key, result.step(), ExecutedAction(result, row.behaviour()));
    }
    state.assembler.AddReward(key, result.step(), FromMsg(result));
  }
  if (row.has_features()) state.assembler.AddObservation(key, row.step(), FromMsg(row));
}

void EpisodeRunner::HandOver(RunState& state, const OnEpisode& on_episode,
                             const RunHooks& hooks) {
  if (hooks.on_transitions) {
    auto ready = state.assembler.TakeStreamed();
    if (!ready.empty()) hooks.on_transitions(std::move(ready));
  }
  for (auto& done : state.assembler.TakeCompleted()) {
    state.scheduler.Finish(done.env_id, done.key);
    state.Close(done.key);
    if (done.failed) {
      ++counters_.failed;
      core::Logger("runner")->error("episode {} failed: {}", done.key.episode_id, done.failure);
    } else {
      ++counters_.committed;
    }
    on_episode(std::move(done));
  }
}

}  // namespace pursuit::services
