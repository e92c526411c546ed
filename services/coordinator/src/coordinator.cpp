#include "pursuit/services/coordinator.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <map>
#include <sstream>
#include <thread>

#include "pursuit/coord/run_ledger.hpp"
#include "pursuit/core/checkpoint_store.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/core/progress_bar.hpp"
#include "pursuit/core/seeding.hpp"
#include "pursuit/msg/evalPubSubTypes.h"
#include "pursuit/msg/experiencePubSubTypes.h"
#include "pursuit/msg/learnerPubSubTypes.h"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/episode_runner.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/report.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/services/topics.hpp"
#include "pursuit/transport/request_reply.hpp"

namespace pursuit::services {

namespace {
constexpr size_t kTransitionsPerExperience = 256;  // keeps samples well under 64 KiB

double SumOverLearners(const PeerDirectory& peers, const std::string& counter) {
  double total = 0.0;
  for (const auto& s : peers.Live("learner")) total += CounterValue(s, counter, 0);
  return total;
}
using CheckpointRequester =
    transport::Requester<msg::CheckpointRequestPubSubType, msg::CheckpointReplyPubSubType>;

// Asks the learner to write (or restore) a checkpoint; a write first waits for the experience
// the ledger counts and pays the replay debt. Throws with the learner's error.
msg::CheckpointReply CallLearner(CheckpointRequester& requester, const msg::CheckpointRequest& request,
                                 double wait_for_service_s,
                                 const std::function<bool()>& learner_gone = {}) {
  if (!requester.WaitForService(
          std::chrono::milliseconds(static_cast<int64_t>(wait_for_service_s * 1000.0)))) {
    throw std::runtime_error("no learner answers checkpoint requests on the domain");
  }
  // A restore is idempotent and is sent again every 2 s (for up to 60 s) until a learner answers:
  // requests and replies are volatile, and matching is not symmetric in time. Just after a
  // learner died DDS still matches its endpoints for the participant lease, so the service looks
  // present while the new learner's reader is not matched yet; and our reply reader may know the
  // learner's writer before that writer knows it, so the reply is lost (a restarted coordinator
  // waited 5 s for its first one). A write is sent once and may take long (the learner first
  // pays its replay debt).
  const bool restore = request.restore();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(restore ? 60 : 900);
  std::optional<msg::CheckpointReply> reply;
  while (!reply && std::chrono::steady_clock::now() < deadline) {
    reply = requester.Call(request, std::chrono::seconds(restore ? 2 : 900), learner_gone);
    if (!restore || (learner_gone && learner_gone())) break;
  }
  const std::string what = request.restore() ? "restore checkpoint from " : "checkpoint ";
  if (!reply) throw std::runtime_error("the learner did not " + std::string(request.restore() ? "restore" : "write") + " checkpoint " + request.path() + " in time");
  if (reply->status() != 0) throw std::runtime_error(what + request.path() + ": " + reply->error());
  return *reply;
}

nlohmann::json CheckpointJson(const msg::CheckpointReply& reply) {
  return {{"path", reply.path()},
          {"seq", reply.seq()},
          {"sha256", reply.sha256()},
          {"write_s", reply.seconds()},
          {"replay_updates", reply.updates()},
          {"replay_transitions", reply.transitions()},
          {"policy_version", reply.version()}};
}

// report.json's eval_curve: the points of eval.every, with what the training scenario's robot
// reads from them (the head: the first point that pursues with lag within one control period).
nlohmann::json EvalCurveJson(const Experiment& experiment, const nlohmann::json& points,
                             double paused_s) {
  nlohmann::json curve = {{"every_episodes", experiment.eval.every},
                          {"scenario", experiment.train.scenario},
                          {"points", points},
                          {"paused_s", paused_s}};
  robots::Robots()
      .Build(experiment.train.scenario, ScenarioOverrides(experiment, experiment.train.scenario),
             "run")
      ->DescribeEvalCurve(curve);
  return curve;
}

// metrics.csv's rows (the header skipped), for the report's plots of a resumed run.
std::vector<std::vector<double>> ReadMetricsRows(const std::string& path) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(path);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (header || line.empty()) {
      header = false;
      continue;
    }
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace

void WaitForServices(const PeerDirectory& peers, const std::vector<std::string>& kinds,
                     double timeout_s) {
  const double until = core::MonotonicSeconds() + timeout_s;
  std::vector<std::string> missing;
  do {
    missing.clear();
    for (const auto& k : kinds) {
      if (peers.Live(k).empty()) missing.push_back(k);
    }
    if (missing.empty()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } while (core::MonotonicSeconds() < until);
  std::string refused;
  if (peers.Refused() > 0) {
    refused = "; " + std::to_string(peers.Refused()) +
              " peer(s) were refused for a mismatched message schema";
  }
  throw std::runtime_error("no live " + core::JoinNames(missing) + " service on the domain after " +
                           std::to_string(static_cast<int>(timeout_s)) + " s" + refused);
}

ResumePoint LoadResumePoint(const std::string& run_dir) {
  ResumePoint point;
  point.started_at = core::MonotonicSeconds();
  const std::string dir = run_dir + "/checkpoints";
  if (!std::filesystem::is_directory(dir)) {
    throw core::UsageError("--resume " + run_dir + ": no checkpoints directory (" + dir +
                           "); only runs of a learning behaviour write checkpoints");
  }
  const core::CheckpointStore store(dir, 3, "learner");
  const auto loaded = store.LoadNewestValid();
  point.rejected = store.Warnings();
  if (!loaded) {
    std::string why = point.rejected.empty() ? " (no checkpoint files)" : "";
    for (const auto& w : point.rejected) why += "\n  rejected: " + w;
    throw core::UsageError("--resume " + run_dir + ": no valid checkpoint in " + dir + why);
  }
  point.seq = loaded->seq;
  point.learner_path = store.PartPath(loaded->seq, "learner");
  const auto ledger = loaded->parts.find("ledger");
  if (ledger == loaded->parts.end()) {
    throw core::UsageError("--resume " + run_dir + ": checkpoint " + std::to_string(loaded->seq) +
                           " has no ledger part (" + store.PartPath(loaded->seq, "ledger") + ")");
  }
  try {
    point.ledger = nlohmann::json::parse(ledger->second);
    (void)coord::RunLedger::FromJson(point.ledger);  // every field a resume reads
  } catch (const std::exception& e) {
    throw core::UsageError("--resume " + run_dir + ": ledger " +
                           store.PartPath(loaded->seq, "ledger") + " is unusable: " + e.what());
  }
  for (const auto& w : point.rejected) core::Logger("coordinator")->warn("resume: {}", w);
  return point;
}

nlohmann::json RequestEvaluation(transport::Participant& participant, const std::string& client_id,
                                 const std::string& policy, const std::string& scenario,
                                 const std::string& scenario_yaml, uint32_t episodes,
                                 uint32_t repeats, uint64_t seed, double timeout_s) {
  transport::Requester<msg::EvalRequestPubSubType, msg::EvalReportPubSubType> requester(
      participant, topics::kEvalService, client_id);
  if (!requester.WaitForService(std::chrono::seconds(15))) {
    throw std::runtime_error("no evaluator answers on the domain");
  }
  msg::EvalRequest request;
  request.policy(policy);
  request.scenario(scenario);
  request.scenario_yaml(scenario_yaml);
  request.episodes(episodes);
  request.repeats(repeats);
  request.seed(seed);
  const auto reply = requester.Call(
      request, std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000.0)));
  if (!reply) {
    throw std::runtime_error("the evaluator did not answer within " +
                             std::to_string(static_cast<int>(timeout_s)) + " s");
  }
  if (reply->status() != 0) throw core::UsageError(reply->error());
  return nlohmann::json::parse(reply->result_json());
}

nlohmann::json RunTraining(transport::Participant& participant, const Experiment& experiment,
                           coord::RunDirectory& run, const CoordinatorOptions& options,
                           const std::atomic<bool>& stop) {
  auto log = core::Logger("coordinator");
  const std::string id =
      options.service_id.empty() ? MakeServiceId("coordinator") : options.service_id;
  const core::Stopwatch wall;
  PeerDirectory peers(participant);
  transport::Writer<msg::ExperiencePubSubType> experience(participant, topics::kExperience,
                                                          transport::Purpose::kExperience);
  std::atomic<uint64_t> published{0};
  StatusPublisher status(participant, ServiceIdentity{id, "coordinator", 0}, [&] {
    return Counters{{"transitions_published", static_cast<double>(published.load())}};
  });

  std::vector<std::string> needed{"simulator", "perception", "learner"};
  if (!experiment.eval.scenarios.empty()) needed.push_back("evaluator");
  WaitForServices(peers, needed, experiment.services.wait_for_services_s);
  std::set<std::string> learner_ids;
  for (const auto& l : peers.Live("learner")) learner_ids.insert(l.service_id());
  const size_t learners = learner_ids.size();
  // Experience is volatile: wait until every learner's reader is matched before sending any.
  const double match_until = core::MonotonicSeconds() + 10.0;
  while (experience.MatchedReaders() < static_cast<int>(learners) &&
         core::MonotonicSeconds() < match_until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  log->info("{} simulator(s), {} learner(s) on the domain", peers.Live("simulator").size(),
            learners);

  // On-policy learners (PPO) get every transition as soon as it is complete, and the run lasts
  // ppo.iterations batches of steps; the others get committed episodes, train.episodes of them.
  const bool streaming = IsOnPolicyBehaviour(experiment.train.behaviour);
  const uint64_t batch_steps =
      static_cast<uint64_t>(experiment.learner.ppo.timesteps_per_batch);
  const uint64_t step_budget =
      streaming ? static_cast<uint64_t>(experiment.learner.ppo_iterations) * batch_steps : 0;
  // Enough episodes for the budget: every snake episode lasts more than 100 steps.
  const int episode_count =
      streaming ? static_cast<int>(step_budget / 32 + 64) : experiment.train.episodes;
  const bool learning = IsLearningBehaviour(experiment.train.behaviour);
  std::unique_ptr<CheckpointRequester> checkpointer;
  if (learning) {
    checkpointer = std::make_unique<CheckpointRequester>(participant, "pursuit/learner/checkpoint",
                                                         id + "-checkpoint");
  }
  const std::string checkpoint_link = run.File("checkpoints/latest");
  nlohmann::json resumed;  // this session's resume, when it is one
  if (options.resume) {
    if (!learning || streaming) {
      throw core::UsageError("--resume: the run trains " + experiment.train.behaviour +
                             "; resuming supports wfnn runs");
    }
    msg::CheckpointRequest request;
    request.behaviour(experiment.train.behaviour);
    request.path(checkpoint_link);
    request.restore(true);
    request.seq(options.resume->seq);
    request.min_version(options.version_floor);
    const msg::CheckpointReply reply = CallLearner(*checkpointer, request, 15.0);
    resumed = {{"from_checkpoint_seq", reply.seq()},
               {"checkpoint", reply.path()},
               {"restored_sha256", reply.sha256()},
               {"identical", reply.identical()},
               {"restored_transitions", reply.transitions()},
               {"restored_updates", reply.updates()},
               {"restore_s", reply.seconds()},
               {"resume_s", core::MonotonicSeconds() - options.resume->started_at},
               {"rejected", options.resume->rejected},
               {"reason", options.resume->reason}};
    if (!reply.identical()) {
      log->error("the restored learner re-serialises to other bytes than checkpoint {}",
                 reply.path());
    }
    log->info("resumed from checkpoint {} ({} transitions, {} updates) in {:.2f} s", reply.seq(),
              reply.transitions(), reply.updates(), resumed["resume_s"].get<double>());
  }

  EpisodeRunner runner(participant, peers,
                       RunnerOptions{topics::kLearnerActor, experiment.services.lease_s, 0.0,
                                     options.version_floor});
  core::ProgressBar bar(streaming ? "train (ppo iterations)" : "train",
                        streaming ? experiment.learner.ppo_iterations : episode_count);
  uint64_t env_steps = 0;
  uint64_t streamed_steps = 0;
  uint64_t episodes_done = 0;
  uint64_t batch_id = 0;
  double batch_reward = 0.0;
  int batch_episodes = 0;
  double reward_sum = 0.0;
  int iteration = 0;
  std::vector<std::vector<double>> curve;  // one row per metrics.csv row
  std::map<uint64_t, double> returns;      // committed episode id -> total reward
  std::map<uint64_t, uint64_t> lengths;    // committed episode id -> transitions
  std::vector<uint64_t> failed_ids;
  std::deque<std::pair<double, double>> last_100;  // (return, length) of the newest episodes
  // What the sessions before this one (of a resumed run) recorded.
  uint64_t published_before = 0;
  uint64_t committed_before = 0;
  uint64_t env_steps_before = 0;
  double train_s_before = 0.0;
  nlohmann::json resumes = nlohmann::json::array();
  if (options.resume) {
    const coord::RunLedger l = coord::RunLedger::FromJson(options.resume->ledger);
    if (l.seed != experiment.seed) {
      throw core::UsageError("--resume: the run's seed is " + std::to_string(l.seed) +
                             "; its episodes' seeds depend on it, so it cannot change (seed=" +
                             std::to_string(experiment.seed) + ")");
    }
    returns = l.returns;
    lengths = l.lengths;
    for (const auto& [episode, total] : returns) {
      reward_sum += total;
      last_100.emplace_back(total, static_cast<double>(lengths[episode]));
      if (last_100.size() > 100) last_100.pop_front();
    }
    failed_ids = l.failed;
    episodes_done = l.episodes_done;
    env_steps = env_steps_before = l.env_steps;
    published_before = l.transitions_published;
    committed_before = returns.size();
    iteration = l.metrics_rows;
    batch_reward = l.batch_reward;
    batch_episodes = l.batch_episodes;
    train_s_before = l.train_s;
    resumes = l.resumed;
    resumes.push_back(resumed);  // later checkpoints' ledgers carry it
    const size_t moved = run.TruncateMetrics(static_cast<size_t>(iteration));
    if (moved > 0) {
      log->warn("metrics.csv: {} row(s) written after checkpoint {} moved to metrics-discarded.csv "
                "(their episodes run again)", moved, options.resume->seq);
    }
    curve = ReadMetricsRows(run.File("metrics.csv"));
  }
  std::set<uint64_t> done_ids;
  for (const auto& [episode, r] : returns) done_ids.insert(episode);
  for (const auto f : failed_ids) done_ids.insert(f);
  std::vector<coord::EpisodeSpec> specs;
  for (int i = 0; i < episode_count; ++i) {
    const auto episode = static_cast<uint64_t>(i);
    if (done_ids.count(episode) != 0) continue;  // committed before the resume
    specs.push_back({episode, core::EpisodeSeed(experiment.seed, episode),
                     experiment.train.scenario,
                     ScenarioOverrides(experiment, experiment.train.scenario),
                     experiment.train.behaviour});
  }
  // The coordinator's ledger, saved with every checkpoint (see coordinator.hpp).
  const auto make_ledger = [&] {
    coord::RunLedger l;
    l.experiment = experiment.name;
    l.seed = experiment.seed;
    l.behaviour = experiment.train.behaviour;
    l.episodes_planned = episode_count;
    l.episodes_done = episodes_done;
    l.returns = returns;
    l.lengths = lengths;
    l.failed = failed_ids;
    l.env_steps = env_steps;
    l.transitions_published = published_before + published.load();
    l.metrics_rows = iteration;
    l.batch_reward = batch_reward;
    l.batch_episodes = batch_episodes;
    l.train_s = train_s_before + wall.Seconds();
    l.resumed = resumes;
    return l.ToJson(static_cast<double>(std::time(nullptr)));
  };
  // A learner that leaves the domain ends this session of a learning run (LearnerLost below):
  // its replay buffer and weights are gone, so the run continues from the newest checkpoint. A
  // learner counts as gone after kLearnerSilenceS without a heartbeat, longer than a peer's 1.5 s:
  // under a sanitizer build and two tests at once a live learner's heartbeats paused that long,
  // and a false loss costs a roll-back to the last checkpoint, not just a re-run of episodes. A
  // behaviour that does not learn (tpm, ...) loses nothing with its host: its episodes stall
  // until a learner is back or their leases re-run them.
  constexpr double kLearnerSilenceS = 5.0;
  std::string lost_learner;
  double next_learner_check = 0.0;
  std::map<std::string, double> learner_last_live;
  for (const auto& l : learner_ids) learner_last_live[l] = core::MonotonicSeconds();
  const auto learner_lost = [&] {
    const double now = core::MonotonicSeconds();
    if (!learning || !lost_learner.empty() || now < next_learner_check) return !lost_learner.empty();
    next_learner_check = now + 0.2;
    for (const auto& l : peers.Live("learner")) {
      auto it = learner_last_live.find(l.service_id());
      if (it != learner_last_live.end()) it->second = now;
    }
    for (const auto& [l, last] : learner_last_live) {
      if (now - last > kLearnerSilenceS) lost_learner = l;
    }
    return !lost_learner.empty();
  };
  nlohmann::json checkpoints_written = nlohmann::json::array();
  int checkpoint_failures = 0;
  // A write request for the learner: every transition published so far must be in its buffer.
  const auto write_request = [&] {
    msg::CheckpointRequest request;
    request.behaviour(experiment.train.behaviour);
    request.path(checkpoint_link);
    request.expect_transitions(published.load());
    return request;
  };
  const auto write_checkpoint = [&](double wait_for_service_s) {
    msg::CheckpointRequest request = write_request();
    request.ledger(make_ledger().dump());
    const msg::CheckpointReply reply =
        CallLearner(*checkpointer, request, wait_for_service_s, learner_lost);
    checkpoints_written.push_back({{"seq", reply.seq()},
                                   {"episodes_done", episodes_done},
                                   {"replay_updates", reply.updates()},
                                   {"write_s", reply.seconds()}});
    return reply;
  };
  std::vector<std::string> columns{"iteration", "episodes", "env_steps", "mean_reward",
                                   "steps_per_s", "wall_s"};
  if (streaming) {
    // Seed 002 Figs. 5.3-5.5: mean reward and episode length of the last 100 episodes, and the
    // episodes finished in each iteration.
    columns = {"iteration", "episodes", "env_steps", "mean_reward", "steps_per_s", "wall_s",
               "mean_episode_length", "episodes_in_iteration"};
  }
  const bool sync_replay = experiment.train.sync_replay && !streaming;
  const auto publish = [&](const std::vector<coord::Transition>& transitions) {
    for (size_t start = 0; start < transitions.size(); start += kTransitionsPerExperience) {
      msg::Experience batch;
      batch.coordinator_id(id);
      batch.batch_id(batch_id++);
      batch.replay_at_barrier(sync_replay);
      const size_t end = std::min(transitions.size(), start + kTransitionsPerExperience);
      for (size_t i = start; i < end; ++i) batch.transitions().push_back(ToMsg(transitions[i]));
      // Never drop experience: a full writer history (a slow learner) blocks the run instead.
      if (!experience.WriteReliably(batch, [&] {
            log->warn("experience writer is full (learner slow or gone); retrying");
            return !stop && experience.MatchedReaders() > 0 && !learner_lost();
          })) {
        log->error("experience batch {} of {} transitions not delivered: no learner", batch_id,
                   end - start);
        continue;
      }
      published += end - start;
    }
  };
  // train.sync_replay: a batch's experience waits here until the batch is done, then goes out in
  // episode order, so that the learner trains only between batches.
  std::vector<std::pair<uint64_t, std::vector<coord::Transition>>> held;
  const auto publish_held = [&] {
    std::sort(held.begin(), held.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [episode, transitions] : held) publish(transitions);
    held.clear();
  };
  uint64_t barriers = 0;
  nlohmann::json updates_at_barriers = nlohmann::json::array();
  const auto replay_barrier = [&] {  // the learner pays its debt; the next batch acts after it
    msg::CheckpointRequest request = write_request();
    request.barrier(true);
    const msg::CheckpointReply reply = CallLearner(*checkpointer, request, 15.0, learner_lost);
    ++barriers;
    updates_at_barriers.push_back(reply.updates());
  };
  double paused_s = 0.0;  // in evaluations during training (eval.every), left out of train_s
  const auto progress = [&](long done) {
    if (!options.progress) return;
    const double elapsed = wall.Seconds() - paused_s;
    std::ostringstream suffix;
    suffix.precision(3);
    const double steps = static_cast<double>(streaming ? streamed_steps : env_steps);
    suffix << static_cast<long>(steps / elapsed) << " steps/s"
           << "  mean reward " << (episodes_done ? reward_sum / static_cast<double>(episodes_done) : 0.0);
    if (streaming && !last_100.empty()) {
      double r = 0.0;
      double l = 0.0;
      for (const auto& [ret, len] : last_100) {
        r += ret;
        l += len;
      }
      suffix << " (last 100: " << r / static_cast<double>(last_100.size()) << ", length "
             << l / static_cast<double>(last_100.size()) << ")";
    }
    bar.Update(done, suffix.str());
  };
  uint64_t episodes_at_last_row = 0;
  RunHooks hooks;
  if (streaming) {
    hooks.on_transitions = [&](std::vector<coord::Transition>&& ready) {
      publish(ready);
      streamed_steps += ready.size();
      // One metrics row per PPO batch: the learner updates once per batch_steps streamed steps.
      while (static_cast<uint64_t>(iteration + 1) * batch_steps <= streamed_steps) {
        double r = 0.0;
        double l = 0.0;
        for (const auto& [ret, len] : last_100) {
          r += ret;
          l += len;
        }
        const double n = std::max<double>(1.0, static_cast<double>(last_100.size()));
        const double elapsed = wall.Seconds();
        const std::vector<double> row{
            static_cast<double>(iteration + 1), static_cast<double>(episodes_done),
            static_cast<double>((iteration + 1) * batch_steps), r / n,
            static_cast<double>(streamed_steps) / elapsed, elapsed, l / n,
            static_cast<double>(episodes_done - episodes_at_last_row)};
        episodes_at_last_row = episodes_done;
        run.AppendMetrics(columns, row);
        curve.push_back(row);
        ++iteration;
        progress(iteration);
      }
    };
  }
  hooks.enough = [&] { return (streaming && streamed_steps >= step_budget) || learner_lost(); };

  const auto checkpoint_every = static_cast<uint64_t>(experiment.train.checkpoint_every);  // loader: >= 0
  const auto write_periodic_checkpoint = [&] {
    try {
      publish_held();  // the checkpoint holds every committed episode's experience
      write_checkpoint(15.0);
    } catch (const std::exception& e) {  // the run goes on; the next one may succeed
      ++checkpoint_failures;
      log->warn("periodic checkpoint after {} episodes not written: {}", episodes_done, e.what());
    }
  };
  const auto on_episode = [&](coord::CompletedEpisode&& ep) {
    ++episodes_done;
    const size_t steps = ep.transitions.size();
    if (!ep.failed) {
      if (sync_replay) {
        held.emplace_back(ep.key.episode_id, std::move(ep.transitions));
      } else if (!streaming) {
        publish(ep.transitions);
      }
      env_steps += steps;
      returns[ep.key.episode_id] = ep.total_reward;
      batch_reward += ep.total_reward;
      reward_sum += ep.total_reward;
      last_100.emplace_back(ep.total_reward, static_cast<double>(steps));
      if (last_100.size() > 100) last_100.pop_front();
    }
    if (streaming) return;  // rows and progress follow the PPO batches
    if (ep.failed) {
      failed_ids.push_back(ep.key.episode_id);
    } else {
      lengths[ep.key.episode_id] = steps;
    }
    ++batch_episodes;
    const double elapsed = wall.Seconds() - paused_s;
    if (batch_episodes == experiment.train.episodes_per_batch ||
        episodes_done == static_cast<uint64_t>(episode_count)) {
      const double mean = batch_reward / batch_episodes;
      const std::vector<double> row{static_cast<double>(iteration),
                                    static_cast<double>(episodes_done),
                                    static_cast<double>(env_steps),
                                    mean,
                                    static_cast<double>(env_steps - env_steps_before) / elapsed,
                                    train_s_before + elapsed};
      run.AppendMetrics(columns, row);
      curve.push_back(row);
      ++iteration;
      batch_reward = 0.0;
      batch_episodes = 0;
    }
    progress(static_cast<long>(episodes_done));
    // With sync_replay the periodic checkpoint waits for the batch's end (below): written
    // mid-batch it would make the learner train while the batch still acts.
    if (!sync_replay && checkpointer && checkpoint_every > 0 &&
        episodes_done % checkpoint_every == 0 &&
        episodes_done < static_cast<uint64_t>(episode_count) && !stop && !learner_lost()) {
      write_periodic_checkpoint();
    }
  };

  // eval.every: the evaluator runs the newest checkpoint, frozen, on the training scenario after
  // every N episodes. The run pauses for it (no episode in flight, so none competes for slots or
  // outlives its lease), and train_s at each point leaves the pauses out.
  nlohmann::json eval_points = nlohmann::json::array();
  const auto evaluate_checkpoint = [&](const std::string& checkpoint_path) {
    // The pause is timed on the run's own clock from the instant the point is stamped, so the
    // point's train_s can never exceed a train_s read later (a second stopwatch started a moment
    // earlier could, by microseconds).
    const double pause_began_s = wall.Seconds();
    nlohmann::json point = {{"episodes", episodes_done},
                            {"env_steps", env_steps},
                            {"train_s", train_s_before + pause_began_s - paused_s}};
    try {
      nlohmann::json result =
          RequestEvaluation(participant, id + "-curve", checkpoint_path, experiment.train.scenario,
                            ScenarioOverrides(experiment, experiment.train.scenario),
                            static_cast<uint32_t>(experiment.eval.episodes), 1,
                            core::Mix64(experiment.seed + 1), 600.0);
      result.erase("trace");
      point["result"] = result;
      log->info("evaluation after {} episodes ({} steps): {}", episodes_done, env_steps,
                FormatMetrics(result, experiment.train.scenario));
    } catch (const std::exception& e) {  // the run goes on; the point records why it is empty
      log->warn("evaluation after {} episodes failed: {}", episodes_done, e.what());
      point["error"] = e.what();
    }
    eval_points.push_back(point);
    paused_s += wall.Seconds() - pause_began_s;
  };
  const int eval_every = experiment.eval.every;
  // The same readers for every part.
  if (eval_every > 0 || sync_replay) runner.KeepReadersOpen(hooks);
  size_t begin = 0;
  for (;;) {
    // Parts end at the next multiple of eval.every episodes and, with sync_replay, of
    // episodes_per_batch (a resume may be mid-way).
    const auto episodes_to_multiple = [&](int every) {
      const auto n = static_cast<uint64_t>(every);
      return static_cast<size_t>(n - episodes_done % n);
    };
    size_t end = specs.size();
    if (eval_every > 0) end = std::min(end, begin + episodes_to_multiple(eval_every));
    if (sync_replay) {
      end = std::min(end, begin + episodes_to_multiple(experiment.train.episodes_per_batch));
    }
    const uint64_t done_before_part = episodes_done;
    runner.Run(std::vector<coord::EpisodeSpec>(specs.begin() + static_cast<long>(begin),
                                               specs.begin() + static_cast<long>(end)),
               on_episode, stop, hooks);
    publish_held();
    begin = end;
    if (begin >= specs.size() || stop || learner_lost()) break;
    const bool evaluate = eval_every > 0 && episodes_done % static_cast<uint64_t>(eval_every) == 0;
    // sync_replay: a periodic checkpoint falls due at the end of the batch in which the count of
    // episodes passed a multiple of train.checkpoint_every.
    const bool periodic = sync_replay && checkpointer && checkpoint_every > 0 &&
                          episodes_done / checkpoint_every > done_before_part / checkpoint_every;
    if (periodic && !evaluate) {
      write_periodic_checkpoint();  // it pays the replay debt too
      continue;
    }
    try {
      if (evaluate) {
        evaluate_checkpoint(write_checkpoint(15.0).path());  // it pays the replay debt too
      } else if (sync_replay) {
        replay_barrier();
      }
    } catch (const std::exception& e) {  // as a periodic checkpoint: the run goes on
      if (evaluate) ++checkpoint_failures;
      log->warn("{} after {} episodes failed: {}",
                evaluate ? "checkpoint for the evaluation" : "replay barrier", episodes_done,
                e.what());
    }
  }
  runner.CloseReaders();
  const double train_s = wall.Seconds() - paused_s;
  if (learner_lost() && !stop) {
    const auto& c = runner.Counters();
    throw LearnerLost("learner " + lost_learner + " left the domain after " +
                          std::to_string(episodes_done) + " episode(s); " +
                          std::to_string(c.committed) + " were committed in this session",
                      c.max_policy_version);
  }
  if (options.progress) {
    std::ostringstream suffix;
    suffix << env_steps << " steps in " << static_cast<int>(train_s) << " s";
    bar.Finish(suffix.str());
  }

  // Every committed transition must reach every learner: wait for their counters to catch up.
  const double expected = static_cast<double>(published.load()) * static_cast<double>(learners);
  const double receipt_until = core::MonotonicSeconds() + 10.0;
  while (SumOverLearners(peers, "transitions_received") < expected && core::MonotonicSeconds() < receipt_until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }

  nlohmann::json report;
  report["experiment"] = experiment.name;
  report["seed"] = experiment.seed;
  // Steps of committed episodes; a PPO run also learned from the steps of the episodes it
  // stopped at its end (streamed_steps).
  report["env_steps"] = env_steps;
  if (streaming) {
    report["streamed_steps"] = streamed_steps;
    report["ppo_iterations"] = SumOverLearners(peers, "ppo_iterations");
  }
  report["episodes"] = episodes_done;
  report["train_s"] = train_s_before + train_s;
  // In episode-id order: the same run seed gives the same list however many simulators ran it.
  report["episode_returns"] = nlohmann::json::array();
  for (const auto& [episode, total] : returns) report["episode_returns"].push_back(total);
  const auto& counters = runner.Counters();
  // Whole-run counts: a resumed run adds what the sessions before it committed (a learner that
  // wrote their checkpoint had received every transition they published).
  report["transitions"] = {
      {"published", published_before + published.load()},
      {"received_by_learners",
       static_cast<double>(published_before * learners) +
           SumOverLearners(peers, "transitions_received")},
      {"duplicates_at_learners", SumOverLearners(peers, "duplicate_transitions")},
      {"learners", learners},
      {"committed_episodes", committed_before + counters.committed},
      {"failed_episodes", failed_ids.size()},
      {"retried_attempts", counters.retried},
      {"duplicates_dropped", counters.duplicates},
      {"late_samples_dropped", counters.stale},
      {"max_policy_version", counters.max_policy_version},
      {"version_regressions", counters.version_regressions}};
  if (!streaming) {
    uint64_t sum = 0;
    for (const auto& [episode, n] : lengths) sum += n;
    report["transitions"]["sum_of_episode_lengths"] = sum;
  }

  std::string checkpoint;
  // The checkpoint at the end; after SIGINT/SIGTERM too (for WFNN), if the learner answers, so
  // that nothing committed is lost.
  if (learning && (!stop || !streaming)) {
    try {
      const msg::CheckpointReply reply = write_checkpoint(stop ? 3.0 : 15.0);
      checkpoint = reply.path();
      report["checkpoint"] = CheckpointJson(reply);
    } catch (const std::exception& e) {
      if (!stop && learner_lost()) {
        throw LearnerLost("learner " + lost_learner + " left the domain during the last checkpoint",
                          runner.Counters().max_policy_version);
      }
      if (!stop) throw;
      log->error("no checkpoint written at the stop: {}", e.what());
      report["checkpoint_error"] = e.what();
    }
    if (eval_every > 0 && !checkpoint.empty() && !stop) evaluate_checkpoint(checkpoint);
    report["train_s"] = train_s_before + wall.Seconds() - paused_s;  // ends when the debt is paid
  }
  if (eval_every > 0) report["eval_curve"] = EvalCurveJson(experiment, eval_points, paused_s);
  if (sync_replay) {
    report["sync_replay"] = {{"barriers", barriers}, {"updates_at_barriers", updates_at_barriers}};
  }
  if (learning) {
    report["checkpoints"] = {{"every_episodes", experiment.train.checkpoint_every},
                             {"written", checkpoints_written},
                             {"failed", checkpoint_failures},
                             {"directory", run.File("checkpoints")}};
  }
  if (options.resume) {
    resumed["episodes_before"] = episodes_done - counters.committed - counters.failed;
    resumed["episodes_this_session"] = counters.committed + counters.failed;
    report["resumed"] = resumed;
    report["resumes"] = resumes;  // every resume of the run, this one last
  }

  nlohmann::json eval = nlohmann::json::object();
  nlohmann::json eval_by_policy = nlohmann::json::object();
  for (const auto& policy : experiment.eval.policies) {
    for (const auto& scenario : experiment.eval.scenarios) {
      if (stop) break;
      log->info("evaluating {} on {}", policy, scenario);
      // The trained behaviour is evaluated from its checkpoint, frozen.
      const std::string spec =
          policy == experiment.train.behaviour && !checkpoint.empty() ? checkpoint : policy;
      nlohmann::json result = RequestEvaluation(
          participant, id + "-eval", spec, scenario, ScenarioOverrides(experiment, scenario),
          static_cast<uint32_t>(experiment.eval.episodes),
          static_cast<uint32_t>(experiment.eval.repeats), core::Mix64(experiment.seed + 1), 3600.0);
      result["policy"] = policy;
      eval_by_policy[policy][scenario] = result;
      if (policy == experiment.eval.policies.front()) {
        nlohmann::json summary = result;
        summary.erase("trace");
        eval[scenario] = summary;
      }
    }
  }
  report["eval"] = eval;
  report["wall_s"] = wall.Seconds();
  if (options.restarted_services) report["restarted_services"] = options.restarted_services();
  nlohmann::json stored = report;
  stored["eval_by_policy"] = eval_by_policy;
  for (auto& [policy, scenarios] : stored["eval_by_policy"].items()) {
    for (auto& [scenario, result] : scenarios.items()) result.erase("trace");
  }
  run.WriteReport(stored);
  report["eval_by_policy"] = eval_by_policy;  // with traces, for the plots
  WriteHumanReport(run, report, curve);
  return stored;
}

}  // namespace pursuit::services
