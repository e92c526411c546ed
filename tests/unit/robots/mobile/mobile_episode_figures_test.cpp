// The figures a mobile training episode adds to episodes.csv, through the registry as the
// coordinator reads them: per-minute rates at the scenario's control period (10 Hz).
#include <gtest/gtest.h>

#include <string>

#include "pursuit/robots/registry.hpp"

namespace pursuit::robots {
namespace {

coord::CompletedEpisode Wandered(int steps, int vetoes, int collisions, double m_per_step) {
  coord::CompletedEpisode e;
  e.transitions.resize(static_cast<size_t>(steps));
  e.rewards.resize(static_cast<size_t>(steps));
  for (int i = 0; i < steps; ++i) {
    e.transitions[i].action = {0.5f, i % 2 == 0 ? 0.1f : -0.1f};
    e.rewards[i].ground_truth = {{"distance_m", m_per_step},
                                 {"vetoed", i < vetoes ? 1.0 : 0.0},
                                 {"collided", i < collisions ? 1.0 : 0.0}};
  }
  return e;
}

TEST(MobileEpisodeFigures, AreRatesPerMinuteOfTheEpisode) {
  const auto scenario = Robots().Build("mobile/wander", "", "test");
  const auto names = scenario->EpisodeFigureNames();
  ASSERT_EQ(names, (std::vector<std::string>{"minutes", "distance_per_min", "vetoes_per_min",
                                             "collisions_per_min", "smoothness", "success"}));
  // 300 steps at 10 Hz = half a minute: 3 vetoes, 1 collision, 0.02 m per step (6 m).
  const auto f = scenario->EpisodeFigures(Wandered(300, 3, 1, 0.02));
  ASSERT_EQ(f.size(), names.size());
  EXPECT_DOUBLE_EQ(f[0], 0.5);
  EXPECT_NEAR(f[1], 12.0, 1e-9);
  EXPECT_DOUBLE_EQ(f[2], 6.0);
  EXPECT_DOUBLE_EQ(f[3], 2.0);
  EXPECT_NEAR(f[4], 0.2, 1e-6);  // |dR| = 0.2 every step
  EXPECT_DOUBLE_EQ(f[5], 0.0);
}

TEST(MobileEpisodeFigures, AnEmptyEpisodeHasNoRates) {
  const auto scenario = Robots().Build("mobile/servo", "", "test");
  const auto f = scenario->EpisodeFigures(coord::CompletedEpisode{});
  for (double v : f) EXPECT_EQ(v, 0.0);
}

TEST(EpisodeFigures, OtherRobotsHaveNone) {
  EXPECT_TRUE(Robots().Build("snake/train", "", "test")->EpisodeFigureNames().empty());
  EXPECT_TRUE(Robots().Build("head/swing", "", "test")->EpisodeFigureNames().empty());
}

}  // namespace
}  // namespace pursuit::robots
