// episodes.csv: one row per finished training episode with the robot's figures, the summary
// of report.json's training_figures (consecutive bins of episodes in id order), and a resume
// that keeps the rows of the episodes its checkpoint counted and moves the others out.
#include "pursuit/services/episode_log.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pursuit::services {
namespace {

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/episode_log_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

coord::CompletedEpisode Episode(uint64_t id, size_t steps, double total) {
  coord::CompletedEpisode e;
  e.key.episode_id = id;
  e.total_reward = total;
  e.transitions.resize(steps);
  return e;
}

TEST(EpisodeLog, WritesARowPerEpisodeWithTheRobotsFigures) {
  coord::RunDirectory run(FreshDir("rows"));
  EpisodeLog log(run, {"vetoes_per_min"});
  log.Append(Episode(1, 600, -3.5), {12.0});
  log.Append(Episode(0, 580, -2.0), {20.0});
  EXPECT_EQ(Read(run.File("episodes.csv")),
            "episode,steps,return,vetoes_per_min\n1,600,-3.5,12\n0,580,-2,20\n");
}

TEST(EpisodeLog, SummarisesConsecutiveBinsOfEpisodesInIdOrder) {
  coord::RunDirectory run(FreshDir("bins"));
  EpisodeLog log(run, {"vetoes_per_min"});
  // 16 episodes finishing out of order; vetoes fall with the episode id.
  for (int i = 15; i >= 0; --i) log.Append(Episode(i, 10, i), {100.0 - i});
  const nlohmann::json t = log.Training();
  ASSERT_EQ(t["bins"].size(), static_cast<size_t>(EpisodeLog::kBins));
  EXPECT_EQ(t["names"], nlohmann::json({"vetoes_per_min"}));
  const auto& first = t["bins"][0];
  EXPECT_EQ(first["first_episode"], 0);
  EXPECT_EQ(first["last_episode"], 1);
  EXPECT_EQ(first["episodes"], 2);
  EXPECT_DOUBLE_EQ(first["steps"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(first["mean_return"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(first["vetoes_per_min"].get<double>(), 99.5);
  EXPECT_DOUBLE_EQ(t["bins"][7]["vetoes_per_min"].get<double>(), 85.5);
  EXPECT_EQ(t["bins"][7]["last_episode"], 15);
}

TEST(EpisodeLog, FewerEpisodesThanBinsGiveABinEach) {
  coord::RunDirectory run(FreshDir("few"));
  EpisodeLog log(run, {});
  EXPECT_TRUE(log.Training().is_null());
  log.Append(Episode(0, 5, 1.0), {});
  log.Append(Episode(1, 7, 2.0), {});
  EXPECT_EQ(log.Training()["bins"].size(), 2u);
}

TEST(EpisodeLog, AResumeKeepsTheCountedEpisodesAndMovesTheOthersOut) {
  const std::string dir = FreshDir("resume");
  {
    coord::RunDirectory run(dir);
    EpisodeLog log(run, {"vetoes_per_min"});
    for (uint64_t i = 0; i < 4; ++i) log.Append(Episode(i, 10, 1.0), {static_cast<double>(i)});
  }
  coord::RunDirectory run(dir, true);
  EpisodeLog log(run, {"vetoes_per_min"});
  // The checkpoint counted episodes 0, 1 and 3; episode 2 finished after it and runs again.
  EXPECT_EQ(log.Resume({0, 1, 3}), 1u);
  log.Append(Episode(2, 12, 5.0), {7.0});
  EXPECT_EQ(Read(run.File("episodes.csv")),
            "episode,steps,return,vetoes_per_min\n0,10,1,0\n1,10,1,1\n3,10,1,3\n2,12,5,7\n");
  EXPECT_EQ(Read(run.File("episodes-discarded.csv")), "2,10,1,2\n");
  EXPECT_EQ(log.Training()["bins"].size(), 4u);
}

}  // namespace
}  // namespace pursuit::services
