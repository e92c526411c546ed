// A WFNN learner checkpoint with a full replay buffer, as the learner service writes it: the
// learner's Serialize, CheckpointStore::Save of the learner part with a ledger part (sha256,
// atomic writes with fsync, manifest, link, pruning), then LoadNewestValid and Deserialize (what
// `pursuit train --resume` does before the run goes on). Shapes of head-swing-wfnn.yaml: 9 wires,
// 30 hidden units, replay capacity 20000 (the WfnnConfig default) filled with transitions.
//
//   build/bin/pursuit_wfnn_checkpoint_bench [--capacity 20000] [--repeats 5] [--dir /tmp/x]
//
// Figures are medians over the repeats; loads read what the Save just wrote (page cache).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "pursuit/core/checkpoint_store.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/learn/wfnn.hpp"

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pursuit;
  CLI::App app{"WFNN checkpoint with a full replay buffer: size, write, load and restore times"};
  int capacity = 20000;
  int repeats = 5;
  std::string dir =
      (std::filesystem::temp_directory_path() / "pursuit_wfnn_checkpoint_bench").string();
  app.add_option("--capacity", capacity, "replay capacity (filled)")->check(CLI::PositiveNumber);
  app.add_option("--repeats", repeats, "timed repetitions")->check(CLI::PositiveNumber);
  app.add_option("--dir", dir, "scratch directory (deleted and re-created)");
  CLI11_PARSE(app, argc, argv);

  learn::WfnnConfig config;  // head-swing-wfnn.yaml's learner.wfnn section
  config.wires = 9;
  config.hidden = 30;
  config.learning_rate = 0.01;
  config.gamma = 0.9;
  config.smoothing = 0.01;
  config.exploration_std = 0.3;
  config.replay_capacity = capacity;
  learn::WfnnLearner learner(config);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n01;
  Eigen::VectorXd obs(config.state_size);
  Eigen::VectorXd next(config.state_size);
  Eigen::VectorXd action(config.action_size);
  for (int i = 0; i < capacity; ++i) {
    for (int k = 0; k < config.state_size; ++k) obs(k) = n01(rng);
    for (int k = 0; k < config.state_size; ++k) next(k) = n01(rng);
    action(0) = n01(rng);
    learner.Add(obs, action, n01(rng), next, i % 90 == 89);
  }
  learner.TrainSteps(1000);
  const std::string ledger(2048, ' ');  // about the ledger of an 80-episode run

  std::filesystem::remove_all(dir);
  std::vector<double> serialize_s, save_s, load_s, restore_s;
  size_t bytes = 0;
  bool identical = true;
  for (int r = 0; r < repeats; ++r) {
    core::Stopwatch watch;
    const std::string data = learner.Serialize();
    serialize_s.push_back(watch.Seconds());
    bytes = data.size();
    core::CheckpointStore store(dir, 3, "learner");
    watch.Restart();
    store.Save({{"learner", data}, {"ledger", ledger}});
    save_s.push_back(watch.Seconds());
    watch.Restart();
    const auto loaded = store.LoadNewestValid();
    load_s.push_back(watch.Seconds());
    watch.Restart();
    const auto restored = learn::WfnnLearner::Deserialize(loaded->parts.at("learner"));
    restore_s.push_back(watch.Seconds());
    identical = identical && restored->Serialize() == data;
  }
  std::printf("replay %d transitions (full), %d wires, %d hidden: checkpoint %zu bytes (%.2f MiB)\n",
              capacity, config.wires, config.hidden, bytes, bytes / 1048576.0);
  std::printf("medians of %d: serialize %.1f ms, store save (sha256 + fsync'd atomic writes) %.1f "
              "ms, write total %.1f ms; load+verify %.1f ms, deserialize %.1f ms; "
              "round trip identical: %s\n",
              repeats, 1e3 * Median(serialize_s), 1e3 * Median(save_s),
              1e3 * (Median(serialize_s) + Median(save_s)), 1e3 * Median(load_s),
              1e3 * Median(restore_s), identical ? "yes" : "NO");
  std::filesystem::remove_all(dir);
  return identical ? 0 : 1;
}
