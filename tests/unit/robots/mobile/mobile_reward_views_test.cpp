// Seed 001's reward tables read from the shared observation (mobile_reward_views.hpp): the
// values of Tables 1 and 2 on the observation's own fields, which steps the servo view takes,
// and where it ends a servo episode.
#include <gtest/gtest.h>

#include "pursuit/robots/mobile/mobile_observation.hpp"
#include "pursuit/robots/mobile/mobile_reward_views.hpp"
#include "pursuit/robots/mobile/mobile_rewards.hpp"

namespace pursuit::robots::mobile {
namespace {

using Vec = Eigen::VectorXd;

// An observation with carpet everywhere but `dissimilar` in the bottom row, velocities (t, r)
// and, when `tracking`, the target at pixel error (x, y).
Vec Observation(double t, double r, bool tracking, double x = 0.0, double y = 0.0,
                double dissimilar = 0.0) {
  Vec o = Vec::Zero(learn::kMobileObservationSize);
  for (int col = 0; col < perception::kCarpetCols; ++col) {
    o[learn::kMobileGrid + (perception::kCarpetRows - 1) * perception::kCarpetCols + col] =
        dissimilar;
  }
  o[learn::kMobileT] = t;
  o[learn::kMobileR] = r;
  o[learn::kMobileX] = tracking ? x : 0.0;
  o[learn::kMobileY] = tracking ? y : 0.0;
  o[learn::kMobileTracking] = tracking ? 1.0 : 0.0;
  return o;
}

const sim::MobileRewardWeights kWeights;

TEST(MobileRewardViews, WanderIsTableOneOnTheNextObservationForEveryStep) {
  const auto views = MobileRewardViews(kWeights);
  const Vec before = Observation(0.0, 0.0, true, 0.3, 0.2);  // a servo step counts too
  const Vec after = Observation(0.5, -0.2, false, 0, 0, /*dissimilar=*/0.6);
  const Vec action = (Vec(2) << 0.7, -0.1).finished();
  const auto viewed = views.at("wander")(before, action, after, false);
  ASSERT_TRUE(viewed.has_value());
  perception::CarpetGrid grid{};
  for (int col = 0; col < perception::kCarpetCols; ++col) {
    perception::At(grid, perception::kCarpetRows - 1, col) = 0.6;
  }
  EXPECT_DOUBLE_EQ(viewed->reward,
                   sim::Sum(sim::WanderRewardTerms(grid, 0.5, -0.2, 0.7, -0.1, kWeights)));
  EXPECT_LT(viewed->reward, views.at("wander")(before, action, Observation(0.5, -0.2, false), false)
                                ->reward);  // less carpet in view pays less
  EXPECT_FALSE(viewed->terminated);
  EXPECT_TRUE(views.at("wander")(before, action, after, true)->terminated);  // the env's end
}

TEST(MobileRewardViews, ServoIsTableTwoOnTheTrackedErrorOnlyWhileATargetIsTracked) {
  const auto views = MobileRewardViews(kWeights);
  const auto& servo = views.at("servo");
  const Vec action = (Vec(2) << 0.2, 0.3).finished();
  // Tracked before and after: Table 2 on the tracked error after the step.
  const auto viewed = servo(Observation(0.1, 0.0, true, 0.5, 0.4), action,
                            Observation(0.2, 0.3, true, 0.25, -0.1), false);
  ASSERT_TRUE(viewed.has_value());
  EXPECT_DOUBLE_EQ(viewed->reward,
                   sim::Sum(sim::ServoRewardTerms(0.25, -0.1, 0.2, 0.3, 0.2, 0.3, kWeights)));
  EXPECT_FALSE(viewed->terminated);
  // Nearer the goal position pays more.
  EXPECT_GT(servo(Observation(0.1, 0.0, true, 0.5, 0.4), action,
                  Observation(0.2, 0.3, true, 0.05, 0.0), false)
                ->reward,
            viewed->reward);
  // No target at the step's start: a wandering step, not the servo learner's.
  EXPECT_FALSE(servo(Observation(0.1, 0.0, false), action, Observation(0.2, 0.3, true, 0.5, 0.5),
                     false)
                   .has_value());
  // Tracking lost during the step: the servo episode ends, with the lost penalty.
  const auto lost = servo(Observation(0.1, 0.0, true, 0.9, 0.2), action,
                          Observation(0.2, 0.3, false), false);
  ASSERT_TRUE(lost.has_value());
  EXPECT_TRUE(lost->terminated);
  EXPECT_DOUBLE_EQ(lost->reward, -kWeights.lost);
}

}  // namespace
}  // namespace pursuit::robots::mobile
