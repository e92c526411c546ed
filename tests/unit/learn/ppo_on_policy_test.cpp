#include "pursuit/learn/ppo_on_policy.hpp"

#include <gtest/gtest.h>

namespace pursuit::learn {
namespace {

PpoConfig SmallConfig() {
  PpoConfig c;
  c.observation_size = 3;
  c.action_size = 2;
  c.hidden_sizes = {8};
  c.action_low = {-1.0, -1.0};
  c.action_high = {1.0, 1.0};
  c.timesteps_per_batch = 8;
  c.optim_batch_size = 4;
  c.optim_epochs = 2;
  c.seed = 7;
  return c;
}

Matrix Rows(int n) {
  Matrix m(n, 3);
  for (int i = 0; i < n; ++i) m.row(i) << 0.1 * i, -0.2, 0.3;
  return m;
}

TEST(PpoOnPolicyHost, ActsExactlyOneBatchPerVersionThenUpdates) {
  PpoOnPolicyHost host(std::make_unique<PpoLearner>(SmallConfig()), 0);
  EXPECT_EQ(host.Quota(), 8);
  std::vector<PpoStepKey> keys;
  for (uint32_t s = 0; s < 6; ++s) keys.push_back({1, 0, s});
  const Matrix a = host.Act(keys, Rows(6));
  EXPECT_EQ(a.rows(), 6);
  EXPECT_TRUE((a.array().abs() <= 1.0).all());
  EXPECT_EQ(host.Quota(), 2);
  EXPECT_THROW(host.Act({{2, 0, 0}, {2, 0, 1}, {2, 0, 2}}, Rows(3)), std::invalid_argument);
  host.Act({{2, 0, 0}, {2, 0, 1}}, Rows(2));
  EXPECT_EQ(host.Quota(), 0);  // the batch is acted: envs wait for the update
  const Eigen::VectorXd next = Eigen::VectorXd::Zero(3);
  const unsigned version = host.Learner().Version();
  for (uint32_t s = 0; s < 6; ++s) {
    EXPECT_FALSE(host.AddOutcome({1, 0, s}, 1.0, false, false, next, 0.0));
  }
  EXPECT_FALSE(host.AddOutcome({2, 0, 0}, 1.0, false, false, next, 0.0));
  EXPECT_FALSE(host.AddOutcome({9, 0, 0}, 1.0, false, false, next, 0.0));  // never acted
  const auto stats = host.AddOutcome({2, 0, 1}, 1.0, true, false, next, 0.0);
  ASSERT_TRUE(stats.has_value());
  EXPECT_EQ(stats->steps, 8);
  EXPECT_EQ(stats->segments, 2);
  EXPECT_EQ(host.Learner().Version(), version + 1);
  EXPECT_EQ(host.Quota(), 8);
  EXPECT_EQ(host.Counters().dropped_outcomes, 1);
  EXPECT_EQ(host.Counters().paired, 8);
}

TEST(PpoOnPolicyHost, MissingOutcomesExpireIntoAPartialUpdate) {
  PpoOnPolicyHost host(std::make_unique<PpoLearner>(SmallConfig()), 0);
  std::vector<PpoStepKey> keys;
  for (uint32_t s = 0; s < 8; ++s) keys.push_back({3, 0, s});
  host.Act(keys, Rows(8));
  const Eigen::VectorXd next = Eigen::VectorXd::Zero(3);
  for (uint32_t s = 0; s < 5; ++s) host.AddOutcome({3, 0, s}, 0.5, false, false, next, 10.0);
  EXPECT_FALSE(host.Expire(11.0, 5.0));  // not yet
  const auto stats = host.Expire(16.0, 5.0);
  ASSERT_TRUE(stats.has_value());
  EXPECT_EQ(stats->steps, 5);
  EXPECT_EQ(host.Counters().abandoned_steps, 3);
  EXPECT_EQ(host.Quota(), 8);
}

TEST(PpoOnPolicyHost, StopsLearningAfterMaxIterations) {
  PpoOnPolicyHost host(std::make_unique<PpoLearner>(SmallConfig()), 1);
  std::vector<PpoStepKey> keys;
  for (uint32_t s = 0; s < 8; ++s) keys.push_back({4, 0, s});
  host.Act(keys, Rows(8));
  const Eigen::VectorXd next = Eigen::VectorXd::Zero(3);
  for (uint32_t s = 0; s < 8; ++s) host.AddOutcome({4, 0, s}, 0.5, false, false, next, 0.0);
  EXPECT_TRUE(host.Done());
  EXPECT_GT(host.Quota(), 1000000);
  host.Act({{5, 0, 0}}, Rows(1));  // still acts, records nothing
  EXPECT_FALSE(host.AddOutcome({5, 0, 0}, 0.5, false, false, next, 0.0));
  EXPECT_EQ(host.Learner().Iterations(), 1);
}

}  // namespace
}  // namespace pursuit::learn
