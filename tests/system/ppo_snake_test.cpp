// System test (seed 002 §5.3): PPO on the direct snake agent, through the full five-service
// pipeline with a fixed seed, improves the mean reward within a few iterations, and its frozen
// checkpoint gains more ground on the target than the untrained network.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../integration/test_support.hpp"

namespace pursuit::testing {
namespace {

const std::string kExperiment = SourceDir() + "/deploy/experiments/snake-direct.yaml";

std::vector<std::vector<double>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(PpoSnake, DirectAgentImprovesOverAFewIterations) {
  // 20 iterations left the mean action's return at 0.00-0.15 m (one CI failure at 0.00 against
  // the untrained -0.19 m); 40 gave 0.56-6.4 m (2 of about 10 runs short of the margin, on 4
  // evaluation episodes); 60, evaluated on 8 episodes, leaves the margin below wide.
  constexpr int kIterations = 60;
  constexpr int kEvalEpisodes = 8;
  const std::string out = FreshDir("ppo-snake");
  const auto train = RunCommand(
      Bin("pursuit") + " train " + kExperiment + " --out " + out +
      " --domain 173 --log-level warn --set ppo.iterations=" + std::to_string(kIterations) +
      " --set eval.episodes=" + std::to_string(kEvalEpisodes) +
      " --set eval.repeats=1 --set eval.scenarios=[snake/train]");
  ASSERT_EQ(train.exit_code, 0) << train.output;
  const auto report = ReadJson(out + "/report.json");
  EXPECT_EQ(report["checkpoint"]["replay_updates"], kIterations);  // PPO iterations done
  EXPECT_GE(report["streamed_steps"].get<uint64_t>(), uint64_t{kIterations} * 2048);
  EXPECT_EQ(report["transitions"]["duplicates_at_learners"], 0);

  const auto rows = ReadCsv(out + "/metrics.csv");
  ASSERT_EQ(rows.size(), static_cast<size_t>(kIterations));
  const double first = rows.front()[3];
  const double last = rows.back()[3];  // mean reward of the last 100 episodes
  std::printf("mean episode reward: iteration 1 %.3f, iteration %d %.3f\n", first, kIterations,
              last);
  EXPECT_GT(last, first + 1.0);
  EXPECT_TRUE(std::filesystem::exists(out + "/training_episode_length.png"));
  EXPECT_TRUE(std::filesystem::exists(out + "/ppo_snake-train_trajectory.png"));
  EXPECT_GT(std::filesystem::file_size(out + "/ppo_snake-train_episode.avi"), 1000U);

  // The same evaluation episodes with the untrained network (mean action 0: the snake lies
  // still while the target walks away).
  const auto& trained = report["eval"]["snake/train"];
  const auto untrained_run = RunCommand(
      Bin("pursuit") + " eval --policy ppo --scenario snake/train --episodes " +
      std::to_string(kEvalEpisodes) + " --json" +
      " --log-level warn --domain 174 --experiment " + kExperiment + " --seed " +
      std::to_string(trained["seed"].get<uint64_t>()) + " --out " + out + "/untrained.json");
  ASSERT_EQ(untrained_run.exit_code, 0) << untrained_run.output;
  const auto untrained =
      nlohmann::json::parse(untrained_run.output.substr(untrained_run.output.find('{')));
  std::printf("mean return on snake/train: trained %.2f m, untrained %.2f m\n",
              trained["mean_return"].get<double>(), untrained["mean_return"].get<double>());
  EXPECT_GT(trained["mean_return"].get<double>(), untrained["mean_return"].get<double>() + 1.0);
}

}  // namespace
}  // namespace pursuit::testing
