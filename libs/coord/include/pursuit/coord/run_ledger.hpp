#pragma once
// The coordinator's ledger: what a training run had committed when a checkpoint was written,
// saved beside the learner's part of that checkpoint and read back to resume the run. The one
// place where it becomes JSON (format 1) and back:
//
//   {"format": 1, "experiment", "seed", "behaviour", "episodes_planned", "episodes_done",
//    "episodes_committed", "next_episode_id", "episodes": [[id, return, length], ...],
//    "failed": [id, ...], "env_steps", "transitions_published", "metrics_rows", "streamed_steps",
//    "batch_reward", "batch_episodes", "train_s", "resumed": [...], "wall_time_unix"}

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace pursuit::coord {

struct RunLedger {
  static constexpr int kFormat = 1;
  std::string experiment;
  uint64_t seed = 0;
  std::string behaviour;
  int episodes_planned = 0;
  uint64_t episodes_done = 0;            // committed and failed
  std::map<uint64_t, double> returns;    // committed episode id -> total reward
  std::map<uint64_t, uint64_t> lengths;  // committed episode id -> transitions
  std::vector<uint64_t> failed;          // ids of episodes that ended with an error status
  uint64_t env_steps = 0;
  uint64_t transitions_published = 0;
  int metrics_rows = 0;                  // metrics.csv rows written
  // Steps streamed to an on-policy learner (PPO) up to the batch boundary of the checkpoint:
  // metrics_rows batches of them.
  uint64_t streamed_steps = 0;
  double batch_reward = 0.0;             // of the batch in progress
  int batch_episodes = 0;
  double train_s = 0.0;
  nlohmann::json resumed = nlohmann::json::array();  // one entry per resume so far

  // One past the highest episode id committed or failed.
  uint64_t NextEpisodeId() const;
  nlohmann::json ToJson(double wall_time_unix) const;
  // Throws std::invalid_argument naming the field for another format, a missing field or one
  // of the wrong type.
  static RunLedger FromJson(const nlohmann::json& json);
};

}  // namespace pursuit::coord
