#pragma once
// One session of a training run (RunTraining's; see coordinator.hpp), put together from parts
// with one job each:
//
//   LearnerWatch         the run's learners, and whether one left the domain (LearnerLost)
//   ExperiencePublisher  committed (or streamed) transitions out to every learner; sync_replay's
//                        held batches
//   CheckpointClient     checkpoint writes with the ledger, the resume's restore, the barriers
//   TrainingTally        what the run counted; the one conversion to and from its ledger
//   MetricsLog           metrics.csv and the curve for the plots
//   EpisodeLog           episodes.csv: each training episode's return and robot figures
//   EvalCurve            eval.every's evaluations of checkpoints during training
//   ReportBuilder        report.json and the human report
//
// Run() waits for the services, restores a resumed run's learner, runs the training episodes in
// parts (parts end at eval.every points and, with sync_replay, at batch ends, where checkpoints,
// evaluations and replay barriers happen), writes the last checkpoint (after SIGINT/SIGTERM too)
// and then the report.

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/progress_bar.hpp"
#include "pursuit/services/checkpoint_client.hpp"
#include "pursuit/robots/robot.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/episode_log.hpp"
#include "pursuit/services/episode_runner.hpp"
#include "pursuit/services/eval_curve.hpp"
#include "pursuit/services/experience_publisher.hpp"
#include "pursuit/services/learner_watch.hpp"
#include "pursuit/services/metrics_log.hpp"
#include "pursuit/services/report_builder.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/services/training_tally.hpp"

namespace pursuit::services {

class TrainingRun {
 public:
  TrainingRun(transport::Participant& participant, const Experiment& experiment,
              coord::RunDirectory& run, const CoordinatorOptions& options,
              const std::atomic<bool>& stop);
  // report.json's content; throws as RunTraining does.
  nlohmann::json Run();

 private:
  // --- before the episodes
  void WaitForPeers();
  void Restore();     // a resume: the learner's checkpoint
  void LoadLedger();  // a resume: the tally and metrics of the checkpoint
  std::vector<coord::EpisodeSpec> PlanEpisodes() const;
  // --- the episodes
  void Train();
  size_t PartEnd(size_t begin) const;
  // What falls due between two parts: a checkpoint, an evaluation, a replay barrier.
  void BetweenParts(uint64_t done_before_part);
  void OnEpisode(coord::CompletedEpisode&& ep);
  void OnTransitions(std::vector<coord::Transition>&& ready);
  // Streaming runs: the streamed steps reached k batches, so the learner updates for the k-th
  // time; its metrics.csv row is written here, the ledger of this boundary kept, and every
  // train.checkpoint_every updates a checkpoint of the learner right after update k written.
  void OnBatchBoundary(int k);
  void Progress(long done);
  // --- checkpoints
  nlohmann::json Ledger() const;
  msg::CheckpointReply WriteCheckpoint(double wait_for_service_s);
  void WritePeriodicCheckpoint();
  // --- the end
  void ThrowIfLearnerLost();
  void WaitForReceipt();
  // The checkpoint at the end (its path; empty: none), and the eval.every point after it.
  std::string FinalCheckpoint(ReportBuilder& report);
  nlohmann::json Report(double train_s);

  transport::Participant& participant_;
  const Experiment& experiment_;
  coord::RunDirectory& run_;
  const CoordinatorOptions& options_;
  const std::atomic<bool>& stop_;
  const std::string id_;
  const core::Stopwatch wall_;
  // On-policy learners (PPO) get every transition as soon as it is complete (streaming), and
  // the run lasts ppo.iterations batches of steps; the others get committed episodes,
  // train.episodes of them.
  const bool streaming_;
  const bool learning_;
  const bool sync_replay_;
  const uint64_t batch_steps_;
  const uint64_t step_budget_;
  const int episode_count_;
  const uint64_t checkpoint_every_;
  const int eval_every_;

  PeerDirectory peers_;
  LearnerWatch watch_;
  ExperiencePublisher publisher_;
  StatusPublisher status_;
  std::unique_ptr<CheckpointClient> checkpoints_;  // learning runs only
  nlohmann::json resumed_;                         // this session's resume, when it is one
  // The same for every part: the runner may keep its readers open with them, so they outlive it.
  RunHooks hooks_;
  std::unique_ptr<EpisodeRunner> runner_;  // made once the learner is restored
  core::ProgressBar bar_;
  TrainingTally tally_;
  MetricsLog metrics_;
  std::unique_ptr<robots::Scenario> train_scenario_;  // its per-episode figures
  EpisodeLog episodes_;
  EvalCurve eval_curve_;
  std::vector<coord::EpisodeSpec> specs_;
  // Streaming runs: the newest batch boundary and the ledger taken there (what a checkpoint of
  // the learner right after that update holds; written at SIGINT/SIGTERM).
  int boundary_ = 0;
  nlohmann::json boundary_ledger_;
  // Where the run is, and where a stop (SIGINT/SIGTERM) was first seen, for report.json.
  std::string phase_ = "start-up";
  std::string stopped_in_;
  void EnterPhase(const std::string& phase);
  // A checkpoint (or replay barrier) under way when SIGINT/SIGTERM comes is waited for this
  // long, then given up (the learner may still be paying a replay debt of minutes): a stop ends
  // the command within 3 s. Counted from the first time the stop was seen. The last checkpoint
  // asked because of the stop is waited for as before (the learner answers it at once unless it
  // owes replay updates).
  static constexpr double kCheckpointGraceAtStopS = 1.5;
  double stop_seen_s_ = -1.0;
  bool checkpoint_for_the_stop_ = false;
  bool StopGraceOver();
};

}  // namespace pursuit::services
