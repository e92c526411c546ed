#pragma once
// report.json of a training run, section by section as the run ends: what training did (steps,
// episodes, returns in episode-id order, the whole run's transition counts), the checkpoint at
// the end, the checkpoints and sync_replay barriers, a resume, and the eval section (each
// (policy, scenario) of the experiment asked of the evaluator, the trained behaviour from its
// checkpoint). Write stores report.json (without the evaluations' traces) and the human report
// with plots (with them). Field names live here only.

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pursuit/coord/run_directory.hpp"
#include "pursuit/msg/learnerPubSubTypes.h"
#include "pursuit/services/checkpoint_client.hpp"
#include "pursuit/services/episode_runner.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/learner_watch.hpp"
#include "pursuit/services/training_tally.hpp"
#include "pursuit/transport/participant.hpp"

namespace pursuit::services {

class ReportBuilder {
 public:
  ReportBuilder(const Experiment& experiment, bool streaming);

  // `train_s`: this session's training seconds; `published`: its transitions published.
  void AddTraining(const TrainingTally& tally, double train_s, uint64_t published,
                   const LearnerWatch& learners, const RunnerCounters& counters);
  void AddCheckpoint(const msg::CheckpointReply& reply);
  void AddCheckpointError(const std::string& what);
  // The whole run's training seconds, when they end later than AddTraining's (the last
  // checkpoint pays the replay debt).
  void SetTrainS(double train_s);
  void AddEvalCurve(nlohmann::json curve);
  void AddSyncReplay(const CheckpointClient* checkpoints);  // null: none
  void AddCheckpoints(const CheckpointClient& checkpoints, const std::string& directory);
  // This session's resume (`resumed`, CheckpointClient::Restore's) and every resume of the run.
  void AddResume(nlohmann::json resumed, const TrainingTally& tally,
                 const RunnerCounters& counters);
  // eval.keep_best: which checkpoint the final evaluation runs (null: none scored, the last).
  void AddBestCheckpoint(const nlohmann::json& best) { report_["best_checkpoint"] = best; }
  // EpisodeLog::Training(): the train scenario's per-episode figures over training (null: none).
  void AddTrainingFigures(const nlohmann::json& figures) {
    if (!figures.is_null()) report_["training_figures"] = figures;
  }
  // The eval section; `checkpoint`: the trained behaviour's checkpoint to evaluate (the last one,
  // or eval.keep_best's; empty: none). A stop ends it at once; the evaluations done before stay.
  void Evaluate(transport::Participant& participant, const std::string& client_id,
                const std::string& checkpoint, const std::atomic<bool>& stop);
  // The run was stopped (SIGINT/SIGTERM) in `phase` (start-up, training, last checkpoint, final
  // evaluation): report.json's "interrupted" says so, and where an evaluation was cut short.
  void SetInterrupted(const std::string& phase);
  // Writes report.json and the human report; returns report.json's content.
  nlohmann::json Write(coord::RunDirectory& run, double wall_s,
                       const std::function<std::vector<std::string>()>& restarted_services,
                       const std::vector<std::vector<double>>& curve);

 private:
  nlohmann::json TransitionsJson(const TrainingTally& tally, uint64_t published,
                                 const LearnerWatch& learners,
                                 const RunnerCounters& counters) const;

  const Experiment& experiment_;
  const bool streaming_;
  nlohmann::json report_;
  nlohmann::json eval_by_policy_ = nlohmann::json::object();
  std::string interrupted_at_;  // the evaluation a stop cut short
};

}  // namespace pursuit::services
