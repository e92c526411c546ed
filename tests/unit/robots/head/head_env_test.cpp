// HeadEnv glue: hand target schedule, reward terms, truncation, proprioception, invalid actions.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "pursuit/robots/head/head_env.hpp"
#include "../sim_test_util.hpp"
#include "quiet_static.hpp"

namespace pursuit::sim {
namespace {

using testing::Step;
using testing::Term;
using testing::Truth;

constexpr double kDeg = M_PI / 180.0;

using testing::QuietStatic;

TEST(HeadEnv, GroundTruthNames) {
  HeadEnv env(DefaultHeadScenario("head/swing"));
  std::vector<std::string> names;
  for (const auto& entry : env.GroundTruth()) names.push_back(entry.first);
  EXPECT_EQ(names, (std::vector<std::string>{"target_bearing_rad", "joint_angle_rad",
                                             "target_x_px", "target_dx_px", "in_view"}));
  EXPECT_EQ(Truth(env, "target_dx_px"), 0.0);  // at reset
  EXPECT_EQ(env.ActionSize(), 1);
  EXPECT_EQ(env.MaxSteps(), 180);  // 12 s at 15 Hz
  EXPECT_DOUBLE_EQ(env.ControlPeriod(), 1.0 / 15.0);
  EXPECT_NEAR(env.FocalLengthPx(), 80.0 / std::tan(25.0 * kDeg), 1e-9);
}

TEST(HeadEnv, HandTargetJumpsAfterHoldTime) {
  HeadEnv env(QuietStatic());  // bearings -10, 8, -4, ... held 2.5 s each, in order
  const double hold_steps = 2.5 * 15.0;  // 37.5
  for (int k = 1; k <= 80; ++k) {
    Step(env, 0.0);
    const double t = env.Reading().time_s;
    EXPECT_NEAR(t, k / 15.0, 1e-12);
    const double expected = k < hold_steps ? -10.0 : (k < 2 * hold_steps ? 8.0 : -4.0);
    EXPECT_NEAR(Truth(env, "target_bearing_rad"), expected * kDeg, 1e-12) << "step " << k;
  }
}

TEST(HeadEnv, HandTargetOrderIsShuffledPerSeed) {
  HeadScenarioConfig c = DefaultHeadScenario("head/static");
  c.hand.hold_s = 1.0 / 15.0;
  HeadEnv env(c);
  std::set<std::vector<long>> orders;
  for (uint64_t seed = 0; seed < 5; ++seed) {
    env.Reset(seed);
    std::vector<long> order{std::lround(Truth(env, "target_bearing_rad") / kDeg)};
    for (size_t k = 1; k < c.hand.bearings_deg.size(); ++k) {
      Step(env, 0.0);
      order.push_back(std::lround(Truth(env, "target_bearing_rad") / kDeg));
    }
    std::vector<long> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted, (std::vector<long>{-10, -8, -4, 3, 8, 10}));  // a permutation
    orders.insert(order);
  }
  EXPECT_GT(orders.size(), 1U);
}

TEST(HeadEnv, RewardTermsAreWeightedNegativeMagnitudes) {
  HeadScenarioConfig c = DefaultHeadScenario("head/swing");
  c.reward.smooth_joint = 0.5;
  c.reward.position = 2.0;
  c.reward.target_velocity = 3.0;
  HeadEnv env(c);
  env.Reset(9);
  double previous_command = 0.0;
  const std::vector<double> actions{0.4, -1.0, 5.0, 5.0, 0.0, -0.2};
  for (double action : actions) {
    const double a[1] = {action};
    const StepOutcome out = env.Step(a);
    ASSERT_EQ(out.terms.size(), 3U);
    EXPECT_EQ(out.terms[0].first, "smooth_joint");
    EXPECT_EQ(out.terms[1].first, "position");
    EXPECT_EQ(out.terms[2].first, "target_velocity");
    const double command = std::clamp(action, -2.0, 2.0);
    EXPECT_DOUBLE_EQ(env.Reading().proprioception[1], command);
    EXPECT_DOUBLE_EQ(env.Reading().proprioception[0], Truth(env, "joint_angle_rad"));
    EXPECT_NEAR(Term(out, "smooth_joint"), -0.5 * std::abs(command - previous_command), 1e-12);
    EXPECT_NEAR(Term(out, "position"), -2.0 * std::abs(Truth(env, "target_x_px")) / 80.0, 1e-12);
    EXPECT_NEAR(Term(out, "target_velocity"), -3.0 * std::abs(Truth(env, "target_dx_px")) / 80.0,
                1e-12);
    for (const auto& term : out.terms) EXPECT_LE(term.second, 0.0);
    EXPECT_NEAR(out.reward,
                Term(out, "smooth_joint") + Term(out, "position") + Term(out, "target_velocity"),
                1e-12);
    EXPECT_LT(out.reward, 0.0);
    previous_command = command;
  }
}

TEST(HeadEnv, CentredStillTargetCostsNothing) {
  HeadScenarioConfig c = QuietStatic();
  c.hand.bearings_deg = {0.0};
  HeadEnv env(c);
  const double a[1] = {0.0};
  const StepOutcome out = env.Step(a);
  EXPECT_EQ(out.reward, 0.0);
  EXPECT_EQ(Truth(env, "in_view"), 1.0);
}

TEST(HeadEnv, TruncatesAtTheStepLimit) {
  HeadScenarioConfig c = QuietStatic();
  c.episode_s = 1.0;  // 15 steps
  c.hand.bearings_deg = {3.0};
  HeadEnv env(c);
  ASSERT_EQ(env.MaxSteps(), 15);
  for (int k = 1; k <= 15; ++k) {
    const double a[1] = {0.0};
    const StepOutcome out = env.Step(a);
    EXPECT_FALSE(out.terminated);
    EXPECT_EQ(out.truncated, k == 15) << k;
    EXPECT_EQ(out.success, k == 15) << k;  // the target is in view at the end
    EXPECT_EQ(env.Reading().step, k);
  }
  env.Reset(1);
  EXPECT_EQ(env.Reading().step, 0);
  EXPECT_EQ(env.Reading().time_s, 0.0);
}

TEST(HeadEnv, TargetOutOfViewIsReported) {
  HeadScenarioConfig c = QuietStatic();
  c.hand.bearings_deg = {40.0};  // beyond the 25 degree half field of view
  c.episode_s = 1.0 / 15.0;
  HeadEnv env(c);
  EXPECT_EQ(Truth(env, "in_view"), 0.0);
  EXPECT_GT(Truth(env, "target_x_px"), 80.0);
  const double a[1] = {0.0};
  const StepOutcome out = env.Step(a);
  EXPECT_TRUE(out.truncated);
  EXPECT_FALSE(out.success);
}

TEST(HeadEnv, InvalidActionsThrowAndChangeNothing) {
  HeadEnv env(DefaultHeadScenario("head/swing"));
  const std::vector<double> none;
  const std::vector<double> two{0.0, 0.0};
  const double nan[1] = {std::numeric_limits<double>::quiet_NaN()};
  const double inf[1] = {-std::numeric_limits<double>::infinity()};
  EXPECT_THROW(env.Step(none), std::invalid_argument);
  EXPECT_THROW(env.Step(two), std::invalid_argument);
  EXPECT_THROW(env.Step(nan), std::invalid_argument);
  EXPECT_THROW(env.Step(inf), std::invalid_argument);
  EXPECT_EQ(env.Reading().step, 0);
  EXPECT_NO_THROW(Step(env, 0.1));
}

}  // namespace
}  // namespace pursuit::sim

namespace pursuit::sim {
namespace {

TEST(HeadEnv, ActionDelayHoldsCommandsBackByWholeSteps) {
  HeadScenarioConfig c = DefaultHeadScenario("head/static");
  c.action_delay_steps = 1;
  c.camera.noise_std = 0.0;
  HeadEnv env(c);
  env.Reset(1);
  const std::vector<double> go{1.0};
  env.Step(go);
  EXPECT_NEAR(env.Reading().proprioception[0], 0.0, 1e-9);  // the command has not arrived yet
  EXPECT_DOUBLE_EQ(env.Reading().proprioception[1], 1.0);   // but it was sent
  env.Step(go);
  EXPECT_GT(env.Reading().proprioception[0], 0.01);  // now the joint moves
}

}  // namespace
}  // namespace pursuit::sim
