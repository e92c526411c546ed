#include "pursuit/services/training_run.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <set>
#include <sstream>
#include <thread>

#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/core/seeding.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

namespace {
uint64_t StepBudget(const Experiment& experiment, bool streaming) {
  const auto batch_steps = static_cast<uint64_t>(experiment.learner.ppo.timesteps_per_batch);
  return streaming ? static_cast<uint64_t>(experiment.learner.ppo_iterations) * batch_steps : 0;
}

// Enough episodes for a streaming run's budget: every snake episode lasts more than 100 steps.
int EpisodeCount(const Experiment& experiment, bool streaming) {
  return streaming ? static_cast<int>(StepBudget(experiment, streaming) / 32 + 64)
                   : experiment.train.episodes;
}
}  // namespace

TrainingRun::TrainingRun(transport::Participant& participant, const Experiment& experiment,
                         coord::RunDirectory& run, const CoordinatorOptions& options,
                         const std::atomic<bool>& stop)
    : participant_(participant),
      experiment_(experiment),
      run_(run),
      options_(options),
      stop_(stop),
      id_(options.service_id.empty() ? MakeServiceId("coordinator") : options.service_id),
      streaming_(IsOnPolicyBehaviour(experiment.train.behaviour)),
      learning_(IsLearningBehaviour(experiment.train.behaviour)),
      sync_replay_(experiment.train.sync_replay && !streaming_),
      batch_steps_(static_cast<uint64_t>(experiment.learner.ppo.timesteps_per_batch)),
      step_budget_(StepBudget(experiment, streaming_)),
      episode_count_(EpisodeCount(experiment, streaming_)),
      checkpoint_every_(static_cast<uint64_t>(experiment.train.checkpoint_every)),  // >= 0
      eval_every_(experiment.eval.every),
      peers_(participant),
      watch_(peers_, learning_),
      publisher_(participant, id_, sync_replay_, stop, [this] { return watch_.Lost(); }),
      status_(participant, ServiceIdentity{id_, "coordinator", 0},
              [this] {
                // (The runner's refusals are in report.json: the runner is made later, on
                // the run's thread.)
                return Counters{
                    {"transitions_published", static_cast<double>(publisher_.Published())},
                    {"refused_peers", static_cast<double>(peers_.Refused())}};
              }),
      bar_(streaming_ ? "train (ppo iterations)" : "train",
           streaming_ ? experiment.learner.ppo_iterations : episode_count_),
      metrics_(run, streaming_),
      train_scenario_(robots::Robots().Build(
          experiment.train.scenario, ScenarioOverrides(experiment, experiment.train.scenario),
          "run")),
      episodes_(run, train_scenario_->EpisodeFigureNames()),
      eval_curve_(participant, id_ + "-curve", experiment, wall_, stop,
                  run.File("best.learner")) {}

nlohmann::json TrainingRun::Run() {
  WaitForPeers();
  if (learning_) {
    checkpoints_ = std::make_unique<CheckpointClient>(
        participant_, id_, experiment_.train.behaviour, run_.File("checkpoints/latest"),
        [this] { return publisher_.Published(); },
        [this] { return watch_.Lost() || StopGraceOver(); });
  }
  if (options_.resume) Restore();
  runner_ = std::make_unique<EpisodeRunner>(
      participant_, peers_,
      RunnerOptions{topics::kLearnerActor, experiment_.services.lease_s, 0.0,
                    options_.version_floor});
  if (options_.resume) LoadLedger();
  specs_ = PlanEpisodes();
  watch_.Start();
  EnterPhase("training");
  Train();
  const double train_s = wall_.Seconds() - eval_curve_.PausedS();
  ThrowIfLearnerLost();
  if (options_.progress) {
    std::ostringstream suffix;
    suffix << tally_.env_steps << " steps in " << static_cast<int>(train_s) << " s";
    bar_.Finish(suffix.str());
  }
  WaitForReceipt();
  return Report(train_s);
}

// ------------------------------------------------------------------ before the episodes

void TrainingRun::WaitForPeers() {
  std::vector<std::string> needed{"simulator", "perception", "learner"};
  if (!experiment_.eval.scenarios.empty()) needed.push_back("evaluator");
  core::Logger("coordinator")
      ->info("waiting for the {} services (up to {:.0f} s)", core::JoinNames(needed),
             experiment_.services.wait_for_services_s);
  WaitForServices(peers_, needed, experiment_.services.wait_for_services_s, &stop_);
  watch_.Enrol();
  publisher_.WaitForReaders(watch_.Count(), 10.0);
  core::Logger("coordinator")
      ->info("{} simulator(s), {} learner(s) on the domain", peers_.Live("simulator").size(),
             watch_.Count());
}

void TrainingRun::Restore() {
  if (!learning_) {
    throw core::UsageError("--resume: the run trains " + experiment_.train.behaviour +
                           ", which learns nothing; there is nothing to resume");
  }
  resumed_ = checkpoints_->Restore(*options_.resume, options_.version_floor);
}

void TrainingRun::LoadLedger() {
  const coord::RunLedger ledger = coord::RunLedger::FromJson(options_.resume->ledger);
  if (ledger.seed != experiment_.seed) {
    throw core::UsageError("--resume: the run's seed is " + std::to_string(ledger.seed) +
                           "; its episodes' seeds depend on it, so it cannot change (seed=" +
                           std::to_string(experiment_.seed) + ")");
  }
  tally_ = TrainingTally::FromLedger(ledger, resumed_);
  metrics_.Resume(static_cast<size_t>(tally_.metrics_rows), options_.resume->seq,
                  tally_.episodes_done);
  const size_t moved = episodes_.Resume(tally_.DoneIds());
  if (moved > 0) {
    core::Logger("coordinator")
        ->warn("episodes.csv: {} row(s) of episodes the checkpoint did not count moved to "
               "episodes-discarded.csv (they run again)",
               moved);
  }
}

std::vector<coord::EpisodeSpec> TrainingRun::PlanEpisodes() const {
  const std::set<uint64_t> done_ids = tally_.DoneIds();
  std::vector<coord::EpisodeSpec> specs;
  for (int i = 0; i < episode_count_; ++i) {
    const auto episode = static_cast<uint64_t>(i);
    if (done_ids.count(episode) != 0) continue;  // committed before the resume
    specs.push_back({episode, core::EpisodeSeed(experiment_.seed, episode),
                     experiment_.train.scenario,
                     ScenarioOverrides(experiment_, experiment_.train.scenario),
                     experiment_.train.behaviour});
  }
  return specs;
}

// ------------------------------------------------------------------ the episodes

void TrainingRun::Train() {
  if (streaming_) {
    hooks_.on_transitions = [this](std::vector<coord::Transition>&& ready) {
      OnTransitions(std::move(ready));
    };
  }
  hooks_.enough = [this] {
    return (streaming_ && tally_.streamed_steps >= step_budget_) || watch_.Lost();
  };
  const auto on_episode = [this](coord::CompletedEpisode&& ep) { OnEpisode(std::move(ep)); };
  size_t begin = 0;
  for (;;) {
    const size_t end = PartEnd(begin);
    const uint64_t done_before_part = tally_.episodes_done;
    runner_->Run(std::vector<coord::EpisodeSpec>(specs_.begin() + static_cast<long>(begin),
                                                 specs_.begin() + static_cast<long>(end)),
                 on_episode, stop_, hooks_);
    publisher_.PublishHeld();
    begin = end;
    if (begin >= specs_.size() || stop_ || watch_.Lost()) break;
    BetweenParts(done_before_part);
  }
}

// Parts end at the next multiple of eval.every episodes and, with sync_replay, of
// episodes_per_batch (a resume may be mid-way).
size_t TrainingRun::PartEnd(size_t begin) const {
  const auto episodes_to_multiple = [&](int every) {
    const auto n = static_cast<uint64_t>(every);
    return static_cast<size_t>(n - tally_.episodes_done % n);
  };
  size_t end = specs_.size();
  if (eval_every_ > 0) end = std::min(end, begin + episodes_to_multiple(eval_every_));
  if (sync_replay_) {
    end = std::min(end, begin + episodes_to_multiple(experiment_.train.episodes_per_batch));
  }
  return end;
}

void TrainingRun::BetweenParts(uint64_t done_before_part) {
  const uint64_t done = tally_.episodes_done;
  const bool evaluate = eval_every_ > 0 && done % static_cast<uint64_t>(eval_every_) == 0;
  // sync_replay: a periodic checkpoint falls due at the end of the batch in which the count of
  // episodes passed a multiple of train.checkpoint_every.
  const bool periodic = sync_replay_ && checkpoints_ && checkpoint_every_ > 0 &&
                        done / checkpoint_every_ > done_before_part / checkpoint_every_;
  if (periodic && !evaluate) {
    WritePeriodicCheckpoint();  // it pays the replay debt too
    return;
  }
  try {
    if (evaluate) {
      const std::string checkpoint = WriteCheckpoint(15.0).path();  // it pays the debt too
      EnterPhase("periodic evaluation");
      eval_curve_.EvaluateAt(checkpoint, tally_, [this] { return watch_.Sums(); });
      EnterPhase("training");
    } else if (sync_replay_) {
      checkpoints_->Barrier();  // the learner pays its debt; the next batch acts after it
    }
  } catch (const std::exception& e) {  // as a periodic checkpoint: the run goes on
    if (evaluate) checkpoints_->CountFailure();
    core::Logger("coordinator")
        ->warn("{} after {} episodes failed: {}",
               evaluate ? "checkpoint for the evaluation" : "replay barrier", done, e.what());
  }
}

void TrainingRun::OnEpisode(coord::CompletedEpisode&& ep) {
  const uint64_t episode = ep.key.episode_id;
  const uint64_t steps = ep.transitions.size();
  if (!ep.failed) {
    episodes_.Append(ep, train_scenario_->EpisodeFigures(ep));
    if (sync_replay_) {
      publisher_.Hold(episode, std::move(ep.transitions));
    } else if (!streaming_) {
      publisher_.Publish(ep.transitions);
    }
  }
  tally_.CountEpisode(episode, ep.failed, ep.total_reward, steps);
  if (streaming_) {  // rows and progress follow the PPO batches (OnBatchBoundary)
    if (!ep.failed) tally_.lengths[episode] = steps;  // for the last 100 of a resumed run
    return;
  }
  tally_.CountInBatch(episode, ep.failed, steps);
  const double elapsed = wall_.Seconds() - eval_curve_.PausedS();
  if (tally_.BatchDone(experiment_.train.episodes_per_batch, episode_count_)) {
    metrics_.AppendBatchRow(tally_, elapsed);
    tally_.EndBatch();
  }
  Progress(static_cast<long>(tally_.episodes_done));
  // With sync_replay the periodic checkpoint waits for the batch's end (BetweenParts): written
  // mid-batch it would make the learner train while the batch still acts.
  if (!sync_replay_ && checkpoints_ && checkpoint_every_ > 0 &&
      tally_.episodes_done % checkpoint_every_ == 0 &&
      tally_.episodes_done < static_cast<uint64_t>(episode_count_) && !stop_ && !watch_.Lost()) {
    WritePeriodicCheckpoint();
  }
}

void TrainingRun::OnTransitions(std::vector<coord::Transition>&& ready) {
  publisher_.Publish(ready);
  tally_.streamed_steps += ready.size();
  // One metrics row per PPO batch: the learner updates once per batch_steps streamed steps.
  while (static_cast<uint64_t>(tally_.metrics_rows + 1) * batch_steps_ <= tally_.streamed_steps) {
    OnBatchBoundary(tally_.metrics_rows + 1);
  }
}

void TrainingRun::OnBatchBoundary(int k) {
  metrics_.AppendStreamedRow(tally_, k, batch_steps_, wall_.Seconds());
  tally_.metrics_rows = k;
  Progress(k);
  // Nothing of the next batch has acted yet: the learner updates with these steps first.
  boundary_ = k;
  boundary_ledger_ = Ledger();
  const auto iterations = static_cast<uint64_t>(experiment_.learner.ppo_iterations);
  const auto update = static_cast<uint64_t>(k);
  if (checkpoints_ && checkpoint_every_ > 0 && update % checkpoint_every_ == 0 &&
      update < iterations && !stop_ && !watch_.Lost()) {
    try {
      checkpoints_->Write(boundary_ledger_, tally_.episodes_done, 15.0, update);
    } catch (const std::exception& e) {  // the run goes on; the next one may succeed
      checkpoints_->CountFailure();
      core::Logger("coordinator")
          ->warn("periodic checkpoint after update {} not written: {}", k, e.what());
    }
  }
}

void TrainingRun::Progress(long done) {
  if (!options_.progress) return;
  const double elapsed = wall_.Seconds() - eval_curve_.PausedS();
  std::ostringstream suffix;
  suffix.precision(3);
  const double steps = static_cast<double>(streaming_ ? tally_.streamed_steps : tally_.env_steps);
  const double episodes = static_cast<double>(tally_.episodes_done);
  suffix << static_cast<long>(steps / elapsed) << " steps/s"
         << "  mean reward " << (tally_.episodes_done ? tally_.reward_sum / episodes : 0.0);
  if (streaming_ && !tally_.last_100.empty()) {
    const TrainingTally::Means last_100 = tally_.Last100();
    suffix << " (last 100: " << last_100.reward << ", length " << last_100.length << ")";
  }
  bar_.Update(done, suffix.str());
}

// ------------------------------------------------------------------ checkpoints

// The coordinator's ledger, saved with every checkpoint (see coordinator.hpp).
nlohmann::json TrainingRun::Ledger() const {
  return tally_.ToLedger(experiment_, episode_count_, publisher_.Published(), wall_.Seconds())
      .ToJson(static_cast<double>(std::time(nullptr)));
}

msg::CheckpointReply TrainingRun::WriteCheckpoint(double wait_for_service_s) {
  return checkpoints_->Write(Ledger(), tally_.episodes_done, wait_for_service_s);
}

void TrainingRun::WritePeriodicCheckpoint() {
  try {
    publisher_.PublishHeld();  // the checkpoint holds every committed episode's experience
    WriteCheckpoint(15.0);
  } catch (const std::exception& e) {  // the run goes on; the next one may succeed
    checkpoints_->CountFailure();
    core::Logger("coordinator")
        ->warn("periodic checkpoint after {} episodes not written: {}", tally_.episodes_done,
               e.what());
  }
}

// ------------------------------------------------------------------ the end

void TrainingRun::ThrowIfLearnerLost() {
  if (!watch_.Lost() || stop_) return;
  const auto& c = runner_->Counters();
  throw LearnerLost("learner " + watch_.LostLearner() + " left the domain after " +
                        std::to_string(tally_.episodes_done) + " episode(s); " +
                        std::to_string(c.committed) + " were committed in this session",
                    c.max_policy_version);
}

// Every committed transition must reach every learner: wait for their counters to catch up.
void TrainingRun::WaitForReceipt() {
  const double expected =
      static_cast<double>(publisher_.Published()) * static_cast<double>(watch_.Count());
  const double receipt_until = core::MonotonicSeconds() + 10.0;
  while (watch_.Sum("transitions_received") < expected &&
         core::MonotonicSeconds() < receipt_until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

// After SIGINT/SIGTERM too, if the learner answers, so that nothing committed is lost: a
// streaming run's is the learner right after the newest batch boundary, with the ledger taken
// there (the steps since were not learned from).
std::string TrainingRun::FinalCheckpoint(ReportBuilder& report) {
  if (stop_ && streaming_ && boundary_ == 0) return "";  // no update to keep
  checkpoint_for_the_stop_ = stop_;  // asked after the stop: waited for as long as it takes
  core::Logger("coordinator")
      ->info("writing the last checkpoint (the learner pays its replay debt first)");
  std::string checkpoint;
  try {
    const msg::CheckpointReply reply =
        stop_ && streaming_
            ? checkpoints_->Write(boundary_ledger_, tally_.episodes_done, 3.0,
                                  static_cast<uint64_t>(boundary_))
            : WriteCheckpoint(stop_ ? 3.0 : 15.0);
    checkpoint = reply.path();
    report.AddCheckpoint(reply);
  } catch (const std::exception& e) {
    if (!stop_ && watch_.Lost()) {
      throw LearnerLost("learner " + watch_.LostLearner() +
                            " left the domain during the last checkpoint",
                        runner_->Counters().max_policy_version);
    }
    if (!stop_) throw;
    core::Logger("coordinator")->error("no checkpoint written at the stop: {}", e.what());
    report.AddCheckpointError(e.what());
  }
  if (eval_every_ > 0 && !checkpoint.empty() && !stop_) {
    eval_curve_.EvaluateAt(checkpoint, tally_, [this] { return watch_.Sums(); });
  }
  // train_s ends when the debt is paid.
  report.SetTrainS(tally_.train_s_before + wall_.Seconds() - eval_curve_.PausedS());
  return checkpoint;
}

bool TrainingRun::StopGraceOver() {
  if (!stop_ || checkpoint_for_the_stop_) return false;
  const double now = core::MonotonicSeconds();
  if (stop_seen_s_ < 0.0) stop_seen_s_ = now;
  return now - stop_seen_s_ >= kCheckpointGraceAtStopS;
}

void TrainingRun::EnterPhase(const std::string& phase) {
  if (stop_) StopGraceOver();  // the grace counts from here at the latest
  if (stop_ && stopped_in_.empty()) stopped_in_ = phase_;
  phase_ = phase;
}

nlohmann::json TrainingRun::Report(double train_s) {
  ReportBuilder report(experiment_, streaming_);
  report.AddTraining(tally_, train_s, publisher_.Published(), watch_, runner_->Counters());
  EnterPhase("last checkpoint");
  const std::string checkpoint = learning_ ? FinalCheckpoint(report) : "";
  if (eval_every_ > 0) report.AddEvalCurve(eval_curve_.Json());
  if (sync_replay_) report.AddSyncReplay(checkpoints_.get());
  if (learning_) report.AddCheckpoints(*checkpoints_, run_.File("checkpoints"));
  if (options_.resume) report.AddResume(resumed_, tally_, runner_->Counters());
  // eval.keep_best: the best-scoring checkpoint of the periodic evaluations, else the last one.
  const std::string best = experiment_.eval.keep_best ? eval_curve_.BestCheckpointPath() : "";
  if (experiment_.eval.keep_best) report.AddBestCheckpoint(eval_curve_.BestCheckpointJson());
  report.AddTrainingFigures(episodes_.Training());
  EnterPhase("final evaluation");
  report.Evaluate(participant_, id_ + "-eval", best.empty() ? checkpoint : best, stop_);
  EnterPhase("report");
  if (!stopped_in_.empty()) report.SetInterrupted(stopped_in_);
  return report.Write(run_, wall_.Seconds(), options_.restarted_services, metrics_.Curve());
}

}  // namespace pursuit::services
