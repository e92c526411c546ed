#include "pursuit/services/metrics_log.hpp"

#include <fstream>

#include "pursuit/core/logging.hpp"
#include "pursuit/services/csv_row.hpp"

namespace pursuit::services {

namespace {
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
    rows.push_back(ParseCsvRow(line));
  }
  return rows;
}
}  // namespace

MetricsLog::MetricsLog(coord::RunDirectory& run, bool streaming)
    : run_(run),
      columns_{"iteration", "episodes", "env_steps", "mean_reward", "steps_per_s", "wall_s"} {
  if (streaming) {
    columns_.insert(columns_.end(), {"mean_episode_length", "episodes_in_iteration"});
  }
}

void MetricsLog::Resume(size_t rows, uint64_t seq, uint64_t episodes_done) {
  episodes_at_last_row_ = episodes_done;
  const size_t moved = run_.TruncateMetrics(rows);
  if (moved > 0) {
    core::Logger("coordinator")
        ->warn("metrics.csv: {} row(s) written after checkpoint {} moved to "
               "metrics-discarded.csv (their episodes run again)",
               moved, seq);
  }
  curve_ = ReadMetricsRows(run_.File("metrics.csv"));
}

void MetricsLog::AppendBatchRow(const TrainingTally& tally, double train_elapsed_s) {
  const double mean = tally.batch_reward / tally.batch_episodes;
  Append({static_cast<double>(tally.metrics_rows), static_cast<double>(tally.episodes_done),
          static_cast<double>(tally.env_steps), mean,
          static_cast<double>(tally.env_steps - tally.env_steps_before) / train_elapsed_s,
          tally.train_s_before + train_elapsed_s});
}

void MetricsLog::AppendStreamedRow(const TrainingTally& tally, int k, uint64_t batch_steps,
                                   double elapsed_s) {
  const TrainingTally::Means last_100 = tally.Last100();
  Append({static_cast<double>(k), static_cast<double>(tally.episodes_done),
          static_cast<double>(static_cast<uint64_t>(k) * batch_steps), last_100.reward,
          static_cast<double>(tally.streamed_steps) / elapsed_s, elapsed_s, last_100.length,
          static_cast<double>(tally.episodes_done - episodes_at_last_row_)});
  episodes_at_last_row_ = tally.episodes_done;
}

void MetricsLog::Append(std::vector<double> row) {
  run_.AppendMetrics(columns_, row);
  curve_.push_back(std::move(row));
}

}  // namespace pursuit::services
