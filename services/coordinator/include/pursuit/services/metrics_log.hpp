#pragma once
// metrics.csv of a training run, and the same rows kept as the curve the report plots. An
// episode run writes one row per batch of train.episodes_per_batch episodes (AppendBatchRow); a
// streaming (PPO) run one row per timesteps_per_batch streamed steps, i.e. per learner update
// (AppendStreamedRow; seed 002 Figs. 5.3-5.5: mean reward and episode length of the last 100
// episodes, and the episodes finished in each iteration). A resumed run keeps the rows its
// checkpoint counted and reads them back for the plots (Resume).

#include <cstdint>
#include <string>
#include <vector>

#include "pursuit/coord/run_directory.hpp"
#include "pursuit/services/training_tally.hpp"

namespace pursuit::services {

class MetricsLog {
 public:
  MetricsLog(coord::RunDirectory& run, bool streaming);

  // Keeps metrics.csv's first `rows` rows (those after checkpoint `seq` move to
  // metrics-discarded.csv: their episodes run again) and reads them back as the curve.
  // `episodes_done`: what the checkpoint counted (a streaming row counts the episodes since).
  void Resume(size_t rows, uint64_t seq, uint64_t episodes_done);
  // The row of the batch just done (tally.BatchDone); `train_elapsed_s`: this session's
  // training seconds so far.
  void AppendBatchRow(const TrainingTally& tally, double train_elapsed_s);
  // The row of streamed batch `k` (1, 2, ...) of `batch_steps` steps; `elapsed_s`: this
  // session's seconds so far.
  void AppendStreamedRow(const TrainingTally& tally, int k, uint64_t batch_steps,
                         double elapsed_s);

  const std::vector<std::vector<double>>& Curve() const { return curve_; }

 private:
  void Append(std::vector<double> row);

  coord::RunDirectory& run_;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> curve_;  // one row per metrics.csv row
  uint64_t episodes_at_last_row_ = 0;       // streaming: episodes_in_iteration
};

}  // namespace pursuit::services
