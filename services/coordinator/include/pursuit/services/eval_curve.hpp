#pragma once
// eval.every: the evaluator runs the newest checkpoint, frozen, on the training scenario after
// every N episodes (report.json's eval_curve). The run pauses for it (no episode in flight, so
// none competes for slots or outlives its lease), and train_s at each point leaves the pauses
// out: PausedS() is what the run's clocks subtract. With eval.keep_best the points run held-out
// episodes and the best-scoring checkpoint is copied to `best_copy_path`, for the final
// evaluation.

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "pursuit/coord/best_checkpoint.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/training_tally.hpp"
#include "pursuit/transport/participant.hpp"

namespace pursuit::services {

class EvalCurve {
 public:
  // `wall`: the run's clock; `stop`: a set flag cuts an evaluation short (SIGINT/SIGTERM);
  // `best_copy_path`: where eval.keep_best keeps the best checkpoint.
  EvalCurve(transport::Participant& participant, std::string client_id,
            const Experiment& experiment, const core::Stopwatch& wall,
            const std::atomic<bool>& stop, std::string best_copy_path);

  using Counters = std::function<std::map<std::string, double>()>;
  // Evaluates `checkpoint_path` on eval.curve_scenario at the point `tally` has reached, and
  // records the learners' counters then (`learner_counters`, read once a heartbeat sent after
  // the checkpoint has come: what each behaviour of a WFNN team has learned from, say). A failed
  // evaluation is logged and recorded in its point; the run goes on.
  void EvaluateAt(const std::string& checkpoint_path, const TrainingTally& tally,
                  const Counters& learner_counters = {});
  double PausedS() const { return paused_s_; }
  // eval.keep_best: the checkpoint the final evaluation runs (empty: none scored, or keep_best
  // off: the last one), and report.json's best_checkpoint.
  std::string BestCheckpointPath() const;
  nlohmann::json BestCheckpointJson() const { return best_.Json(); }
  // report.json's eval_curve: the points, with what the training scenario's robot reads from
  // them (the head: the first point that pursues with lag within one control period).
  nlohmann::json Json() const;

 private:
  const std::string& CurveScenario() const;
  // Offers the point's checkpoint to best_, and copies a new best to best_copy_path_.
  void KeepIfBest(const std::string& checkpoint_path, const nlohmann::json& result,
                  uint64_t episodes, uint64_t env_steps);
  transport::Participant& participant_;
  const std::string client_id_;
  const Experiment& experiment_;
  const core::Stopwatch& wall_;
  const std::atomic<bool>& stop_;
  const std::string best_copy_path_;
  coord::BestCheckpoint best_;
  nlohmann::json points_ = nlohmann::json::array();
  double paused_s_ = 0.0;
};

}  // namespace pursuit::services
