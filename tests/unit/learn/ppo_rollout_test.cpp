// GAE on a hand-computed 3-step example (terminal and truncated ends), per-episode segments of
// interleaved steps, and step validation.

#include "pursuit/learn/ppo_rollout.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace pursuit::learn {
namespace {

constexpr double kGamma = 0.9;
constexpr double kLambda = 0.8;

// r = (1, 2, 3), V = (0.5, 1.0, 1.5), gamma 0.9, lambda 0.8 (gamma lambda = 0.72).
// Terminal (V_3 = 0):
//   d2 = 3 - 1.5 = 1.5                      A2 = 1.5
//   d1 = 2 + 0.9 * 1.5 - 1.0 = 2.35         A1 = 2.35 + 0.72 * 1.5  = 3.43
//   d0 = 1 + 0.9 * 1.0 - 0.5 = 1.4          A0 = 1.4  + 0.72 * 3.43 = 3.8696
// Truncated with V(final observation) = 2:
//   d2 = 3 + 0.9 * 2 - 1.5 = 3.3            A2 = 3.3
//                                           A1 = 2.35 + 0.72 * 3.3   = 4.726
//                                           A0 = 1.4  + 0.72 * 4.726 = 4.80272
constexpr double kRewards[3] = {1.0, 2.0, 3.0};
constexpr double kValues[3] = {0.5, 1.0, 1.5};

TEST(PpoGaeTest, HandComputedTerminalAndTruncated) {
  double adv[3];
  ComputeGae(kRewards, kValues, 3, 0.0, kGamma, kLambda, adv);
  EXPECT_NEAR(adv[2], 1.5, 1e-12);
  EXPECT_NEAR(adv[1], 3.43, 1e-12);
  EXPECT_NEAR(adv[0], 3.8696, 1e-12);
  ComputeGae(kRewards, kValues, 3, 2.0, kGamma, kLambda, adv);
  EXPECT_NEAR(adv[2], 3.3, 1e-12);
  EXPECT_NEAR(adv[1], 4.726, 1e-12);
  EXPECT_NEAR(adv[0], 4.80272, 1e-12);
}

PpoStep Step(uint64_t episode, int t, bool terminal, bool truncated, double next_obs = -1.0) {
  PpoStep s;
  s.episode_id = episode;
  s.observation = Eigen::VectorXd::Constant(2, t);
  s.action = Eigen::VectorXd::Constant(1, 0.1 * t);
  s.reward = kRewards[t];
  s.value = kValues[t];
  s.log_prob = -1.0;
  s.terminal = terminal;
  s.truncated = truncated;
  if (next_obs >= 0.0) s.next_observation = Eigen::VectorXd::Constant(2, next_obs);
  return s;
}

TEST(PpoGaeTest, InterleavedEpisodesAreComputedPerSegment) {
  PpoRolloutBuffer buffer(2, 1);
  // Episode 7 ends terminal, episode 9 is truncated (its final observation is all 42), steps
  // interleaved as parallel environments deliver them.
  buffer.Add(Step(7, 0, false, false));
  buffer.Add(Step(9, 0, false, false));
  buffer.Add(Step(7, 1, false, false));
  buffer.Add(Step(9, 1, false, false));
  buffer.Add(Step(9, 2, false, true, 42.0));
  buffer.Add(Step(7, 2, true, false));
  ASSERT_EQ(buffer.Size(), 6);
  ASSERT_EQ(buffer.Segments().size(), 2U);
  EXPECT_EQ(buffer.Segments()[0].end, PpoSegmentEnd::kTerminal);
  EXPECT_EQ(buffer.Segments()[1].end, PpoSegmentEnd::kTruncated);

  int calls = 0;
  const auto bootstrap = buffer.BootstrapValues([&](const Eigen::VectorXd& obs) {
    ++calls;
    EXPECT_EQ(obs, Eigen::VectorXd::Constant(2, 42.0));
    return 2.0;
  });
  EXPECT_EQ(calls, 1);  // the terminal segment needs no value
  ASSERT_EQ(bootstrap.size(), 2U);
  EXPECT_EQ(bootstrap[0], 0.0);
  EXPECT_EQ(bootstrap[1], 2.0);

  Eigen::VectorXd adv, ret;
  buffer.ComputeAdvantages(kGamma, kLambda, bootstrap, adv, ret);
  // Buffer order: 7/0, 9/0, 7/1, 9/1, 9/2, 7/2.
  EXPECT_NEAR(adv[0], 3.8696, 1e-12);
  EXPECT_NEAR(adv[2], 3.43, 1e-12);
  EXPECT_NEAR(adv[5], 1.5, 1e-12);
  EXPECT_NEAR(adv[1], 4.80272, 1e-12);
  EXPECT_NEAR(adv[3], 4.726, 1e-12);
  EXPECT_NEAR(adv[4], 3.3, 1e-12);
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(ret[i], adv[i] + buffer.Values()[static_cast<size_t>(i)], 1e-12);
  // Observations and actions are stored column per step in arrival order.
  EXPECT_EQ(buffer.Observations()(0, 3), 1.0);
  EXPECT_NEAR(buffer.Actions()(0, 4), 0.2, 1e-15);
}

TEST(PpoGaeTest, OpenSegmentBootstrapsFromNextObservationOrLastValue) {
  PpoRolloutBuffer buffer(2, 1);
  buffer.Add(Step(1, 0, false, false));
  buffer.Add(Step(1, 1, false, false, 5.0));  // still running when the batch is used
  buffer.Add(Step(2, 0, false, false));
  buffer.Add(Step(2, 1, false, false));  // still running, next observation unknown
  const auto bootstrap = buffer.BootstrapValues([](const Eigen::VectorXd&) { return 7.0; });
  ASSERT_EQ(bootstrap.size(), 2U);
  EXPECT_EQ(buffer.Segments()[0].end, PpoSegmentEnd::kOpen);
  EXPECT_EQ(bootstrap[0], 7.0);
  EXPECT_EQ(bootstrap[1], kValues[1]);
}

TEST(PpoGaeTest, StepAfterEpisodeEndStartsNewSegment) {
  PpoRolloutBuffer buffer(2, 1);
  buffer.Add(Step(3, 0, true, false));
  buffer.Add(Step(3, 0, false, false));
  EXPECT_EQ(buffer.Segments().size(), 2U);
  buffer.Clear();
  EXPECT_EQ(buffer.Size(), 0);
  EXPECT_TRUE(buffer.Segments().empty());
}

TEST(PpoGaeTest, TerminalTakesPrecedenceOverTruncated) {
  PpoRolloutBuffer buffer(2, 1);
  buffer.Add(Step(3, 0, true, true));
  EXPECT_EQ(buffer.Segments()[0].end, PpoSegmentEnd::kTerminal);
}

TEST(PpoGaeTest, BadStepsAreRejectedWithReason) {
  PpoRolloutBuffer buffer(2, 1);
  PpoStep s = Step(1, 0, false, true);  // truncated without next observation
  try {
    buffer.Add(s);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("next_observation"), std::string::npos) << e.what();
  }
  s = Step(1, 0, false, false);
  s.observation.resize(3);
  EXPECT_THROW(buffer.Add(s), std::invalid_argument);
  s = Step(1, 0, false, false);
  s.reward = std::nan("");
  EXPECT_THROW(buffer.Add(s), std::invalid_argument);
  s = Step(1, 0, false, false);
  s.action[0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(buffer.Add(s), std::invalid_argument);
  EXPECT_EQ(buffer.Size(), 0);
}

}  // namespace
}  // namespace pursuit::learn
