#pragma once
// episodes.csv of a training run: one row per finished training episode (exploration
// included), in the order they finished: episode id, steps, return, and the figures the train
// scenario's robot measures per episode (Scenario::EpisodeFigures: the mobile robot's distance,
// vetoes and collisions per minute). Seed 001 watches wandering improve during its one long
// run ("as learning continues the number of action vetoes is reduced"); these rows are that
// view of a run, where eval.every's points evaluate frozen checkpoints on a few episodes.
//
// Training() summarises the rows for report.json: the episodes in id order (the order they
// were planned, so the same for every run of a seed) cut into up to kBins consecutive bins, and
// each figure's mean over the episodes of a bin. A failed episode has no row.
//
// A resumed run keeps the rows of the episodes its checkpoint counted and moves the others to
// episodes-discarded.csv (they run again), as metrics.csv does.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "pursuit/coord/run_directory.hpp"
#include "pursuit/coord/transition_assembler.hpp"

namespace pursuit::services {

class EpisodeLog {
 public:
  static constexpr int kBins = 8;

  // `figure_names`: the train scenario's EpisodeFigureNames().
  EpisodeLog(coord::RunDirectory& run, std::vector<std::string> figure_names);

  // A resume: keeps the rows of `done` episodes; returns how many rows moved out.
  size_t Resume(const std::set<uint64_t>& done);
  // `figures`: one per figure name (Scenario::EpisodeFigures).
  void Append(const coord::CompletedEpisode& episode, const std::vector<double>& figures);

  // report.json's training_figures: {"names", "bins": [{"first_episode", "last_episode",
  // "episodes", "steps", "mean_return", <name>: mean, ...}]}; null without rows.
  nlohmann::json Training() const;

 private:
  coord::RunDirectory& run_;
  std::vector<std::string> columns_;  // episode, steps, return, then the figures
  std::vector<std::vector<double>> rows_;
  std::ofstream out_;
  void Open(bool append);
};

}  // namespace pursuit::services
