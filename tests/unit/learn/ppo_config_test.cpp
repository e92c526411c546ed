// Table 5.1 defaults, the linear schedule and config validation.

#include "pursuit/learn/ppo_config.hpp"

#include <gtest/gtest.h>

#include "pursuit/core/errors.hpp"
#include "pursuit/learn/ppo_learner.hpp"

namespace pursuit::learn {
namespace {

TEST(PpoConfigTest, DefaultsAreTable51) {
  const PpoConfig c;
  EXPECT_EQ(c.timesteps_per_batch, 2048);
  EXPECT_EQ(c.clip_param, 0.2);
  EXPECT_EQ(c.entropy_coeff, 0.0);
  EXPECT_EQ(c.optim_epochs, 10);
  EXPECT_EQ(c.optim_stepsize, 3e-4);
  EXPECT_EQ(c.optim_batch_size, 64);
  EXPECT_EQ(c.gamma, 0.99);
  EXPECT_EQ(c.lambda, 0.95);
  EXPECT_EQ(c.schedule, PpoSchedule::kLinear);
  EXPECT_EQ(c.total_timesteps, 550 * 2048);
  EXPECT_EQ(c.observation_size, 49);
  EXPECT_EQ(c.action_size, 8);
  EXPECT_EQ(c.hidden_sizes, (std::vector<int>{64, 64}));
  EXPECT_TRUE(ValidatePpoConfig(c).empty());
}

TEST(PpoConfigTest, LinearScheduleFallsFromOneToZero) {
  EXPECT_EQ(PpoScheduleMultiplier(PpoSchedule::kLinear, 0, 1000), 1.0);
  EXPECT_NEAR(PpoScheduleMultiplier(PpoSchedule::kLinear, 250, 1000), 0.75, 1e-15);
  EXPECT_EQ(PpoScheduleMultiplier(PpoSchedule::kLinear, 1000, 1000), 0.0);
  EXPECT_EQ(PpoScheduleMultiplier(PpoSchedule::kLinear, 5000, 1000), 0.0);  // never negative
  EXPECT_EQ(PpoScheduleMultiplier(PpoSchedule::kConstant, 5000, 1000), 1.0);
}

TEST(PpoConfigTest, LearnerAppliesScheduleToStepSizeAndClip) {
  PpoConfig c;
  c.observation_size = 2;
  c.action_size = 1;
  c.action_low = {-1.0};
  c.action_high = {1.0};
  c.hidden_sizes = {4};
  c.timesteps_per_batch = 8;
  c.optim_batch_size = 4;
  c.optim_epochs = 1;
  c.total_timesteps = 32;
  PpoLearner learner(c);
  for (int iteration = 0; iteration < 3; ++iteration) {
    for (int t = 0; t < 8; ++t) {
      PpoStep s;
      s.episode_id = 1;
      s.observation = Eigen::VectorXd::Constant(2, t);
      s.action = Eigen::VectorXd::Constant(1, 0.1);
      s.reward = 1.0;
      s.terminal = t == 7;
      learner.AddStep(s);
    }
    const double expected = 1.0 - 8.0 * iteration / 32.0;
    const PpoUpdateStats stats = learner.Update();
    EXPECT_NEAR(stats.multiplier, expected, 1e-15);
    EXPECT_NEAR(stats.stepsize, 3e-4 * expected, 1e-15);
    EXPECT_NEAR(stats.clip_param, 0.2 * expected, 1e-15);
    EXPECT_EQ(stats.minibatches, 2);
  }
  EXPECT_EQ(learner.TimestepsSoFar(), 24);
}

TEST(PpoConfigTest, ValidationReportsEveryProblem) {
  PpoConfig c;
  c.action_size = 3;  // bounds still have 8 entries
  c.clip_param = 0.0;
  c.optim_batch_size = 0;
  const auto problems = ValidatePpoConfig(c);
  EXPECT_EQ(problems.size(), 4U);
  try {
    PpoLearner learner(c);
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.Problems().size(), 4U);
    EXPECT_NE(std::string(e.what()).find("ppo.action_low"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("ppo.clip_param"), std::string::npos);
  }
}

}  // namespace
}  // namespace pursuit::learn
