#include "pursuit/robots/snake/snake_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace pursuit::eval {
namespace {

SnakeEpisodeResult Episode(bool success, int length, double reward) {
  SnakeEpisodeResult e;
  e.success = success;
  e.length = length;
  e.total_reward = reward;
  e.final_distance_m = success ? 4.0 : 15.5;
  return e;
}

TEST(SnakeSummary, MeanStdLengthsAndReturns) {
  // Rates 3/4, 1/4, 2/4: mean 0.5, population std sqrt((0.0625 + 0.0625 + 0) / 3).
  const std::vector<std::vector<SnakeEpisodeResult>> runs = {
      {Episode(true, 1024, 2.0), Episode(true, 1024, 3.0), Episode(true, 900, 1.0),
       Episode(false, 100, -4.0)},
      {Episode(false, 50, -5.0), Episode(false, 60, -6.0), Episode(true, 1024, 2.5),
       Episode(false, 70, -7.0)},
      {Episode(true, 1000, 1.5), Episode(false, 80, -3.0), Episode(true, 1024, 0.5),
       Episode(false, 90, -2.5)}};
  const SnakeSummary s = SummariseSnake(runs);
  EXPECT_EQ(s.episodes, 4);
  EXPECT_EQ(s.repeats, 3);
  ASSERT_EQ(s.success_per_repeat.size(), 3U);
  EXPECT_DOUBLE_EQ(s.success_per_repeat[0], 0.75);
  EXPECT_DOUBLE_EQ(s.success_per_repeat[1], 0.25);
  EXPECT_DOUBLE_EQ(s.success_per_repeat[2], 0.5);
  EXPECT_DOUBLE_EQ(s.success_mean, 0.5);
  EXPECT_NEAR(s.success_std, std::sqrt(0.125 / 3.0), 1e-15);  // population, not sample (/2)
  EXPECT_DOUBLE_EQ(s.mean_episode_length,
                   (1024 + 1024 + 900 + 100 + 50 + 60 + 1024 + 70 + 1000 + 80 + 1024 + 90) / 12.0);
  EXPECT_DOUBLE_EQ(s.mean_return,
                   (2.0 + 3.0 + 1.0 - 4.0 - 5.0 - 6.0 + 2.5 - 7.0 + 1.5 - 3.0 + 0.5 - 2.5) / 12.0);
}

TEST(SnakeSummary, OneRepeatHasZeroStd) {
  const SnakeSummary s = SummariseSnake({{Episode(true, 10, 1.0), Episode(false, 20, 2.0)}});
  EXPECT_EQ(s.repeats, 1);
  EXPECT_EQ(s.episodes, 2);
  EXPECT_DOUBLE_EQ(s.success_mean, 0.5);
  EXPECT_DOUBLE_EQ(s.success_std, 0.0);
  EXPECT_DOUBLE_EQ(s.mean_episode_length, 15.0);
  EXPECT_DOUBLE_EQ(s.mean_return, 1.5);
}

TEST(SnakeSummary, AllOrNothingRatesStayInUnitInterval) {
  const SnakeSummary s = SummariseSnake({{Episode(true, 1, 0)}, {Episode(false, 1, 0)}});
  EXPECT_DOUBLE_EQ(s.success_mean, 0.5);
  EXPECT_DOUBLE_EQ(s.success_std, 0.5);  // the largest possible for rates in [0, 1]
  for (double r : s.success_per_repeat) {
    EXPECT_GE(r, 0.0);
    EXPECT_LE(r, 1.0);
  }
}

TEST(SnakeSummary, EmptyIsZeros) {
  const SnakeSummary none = SummariseSnake({});
  EXPECT_EQ(none.repeats, 0);
  EXPECT_EQ(none.episodes, 0);
  EXPECT_DOUBLE_EQ(none.success_mean, 0.0);
  EXPECT_DOUBLE_EQ(none.mean_episode_length, 0.0);
  EXPECT_TRUE(none.success_per_repeat.empty());
  // An empty repeat counts as rate 0 (and adds no episodes to the means).
  const SnakeSummary holes = SummariseSnake({{Episode(true, 8, 1.0)}, {}});
  EXPECT_EQ(holes.repeats, 2);
  EXPECT_DOUBLE_EQ(holes.success_mean, 0.5);
  EXPECT_DOUBLE_EQ(holes.mean_episode_length, 8.0);
}

TEST(SnakeSummary, JsonKeys) {
  const SnakeSummary s = SummariseSnake({{Episode(true, 1024, 2.0), Episode(false, 24, -1.0)},
                                         {Episode(true, 512, 1.0), Episode(true, 1024, 3.0)}});
  const nlohmann::json j = ToJson(s);
  EXPECT_EQ(j.size(), 7U);
  EXPECT_DOUBLE_EQ(j.at("success_mean").get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(j.at("success_std").get<double>(), 0.25);
  EXPECT_EQ(j.at("episodes").get<int>(), 2);
  EXPECT_EQ(j.at("repeats").get<int>(), 2);
  EXPECT_DOUBLE_EQ(j.at("mean_episode_length").get<double>(), 646.0);
  EXPECT_DOUBLE_EQ(j.at("mean_return").get<double>(), 1.25);
  ASSERT_TRUE(j.at("success_per_repeat").is_array());
  EXPECT_EQ(j.at("success_per_repeat").get<std::vector<double>>(), (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(nlohmann::json::parse(j.dump()), j);
}

}  // namespace
}  // namespace pursuit::eval
