#pragma once
// What a training run has counted so far: episodes done, steps, each committed episode's return
// and length, the failed ids, the newest 100 episodes, the metrics batch in progress, and what
// the sessions before a resume recorded. It is the state a checkpoint's ledger saves, so the one
// place where it becomes a coord::RunLedger and back is here (ToLedger, FromLedger): a new
// counter is added in one struct and its two conversions, not in the coordinator's loop.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pursuit/coord/run_ledger.hpp"

namespace pursuit::services {

struct Experiment;

struct TrainingTally {
  uint64_t episodes_done = 0;             // committed and failed
  uint64_t env_steps = 0;                 // steps of committed episodes
  uint64_t streamed_steps = 0;            // streaming runs: steps sent as they completed
  double reward_sum = 0.0;                // over committed episodes
  std::map<uint64_t, double> returns;     // committed episode id -> total reward
  std::map<uint64_t, uint64_t> lengths;   // committed episode id -> transitions (episode runs)
  std::vector<uint64_t> failed_ids;       // (episode runs)
  std::deque<std::pair<double, double>> last_100;  // (return, length) of the newest episodes
  int metrics_rows = 0;                   // metrics.csv rows written
  double batch_reward = 0.0;              // of the metrics batch in progress
  int batch_episodes = 0;
  // What the sessions before this one (of a resumed run) recorded.
  uint64_t published_before = 0;
  uint64_t committed_before = 0;
  uint64_t env_steps_before = 0;
  double train_s_before = 0.0;
  nlohmann::json resumes = nlohmann::json::array();  // every resume of the run, this one last

  // An episode finished: counted, and a committed one's return and steps.
  void CountEpisode(uint64_t episode_id, bool failed, double total_reward, uint64_t steps);
  // Episode runs (not streaming) also keep its id among the failed or its length, and count it
  // in the metrics batch.
  void CountInBatch(uint64_t episode_id, bool failed, uint64_t steps);
  // The batch is full (episodes_per_batch), or the run's last episode is in.
  bool BatchDone(int episodes_per_batch, int episode_count) const;
  // Its row was written: the next batch starts.
  void EndBatch();

  struct Means {
    double reward = 0.0;
    double length = 0.0;
  };
  // Mean return and length of the newest 100 episodes (0 when there is none).
  Means Last100() const;
  // Ids of the episodes committed or failed (a resume does not run them again).
  std::set<uint64_t> DoneIds() const;

  // The run's ledger with this tally (see coordinator.hpp): `published` transitions and
  // `train_s` seconds of training in this session.
  coord::RunLedger ToLedger(const Experiment& experiment, int episodes_planned,
                            uint64_t published, double train_s) const;
  // A resumed run's tally from its checkpoint's ledger; `resumed` (this resume) is added to the
  // ledger's resumes.
  static TrainingTally FromLedger(const coord::RunLedger& ledger, const nlohmann::json& resumed);
};

}  // namespace pursuit::services
