// The infra-red veto and both reward tables (seed 001 Tables 1 and 2).
#include <gtest/gtest.h>

#include <vector>

#include "pursuit/robots/mobile/mobile_rewards.hpp"
#include "pursuit/robots/mobile/mobile_veto.hpp"

namespace pursuit::sim {
namespace {

double Term(const RewardTerms& terms, const std::string& name) {
  for (const auto& [k, v] : terms) {
    if (k == name) return v;
  }
  ADD_FAILURE() << "no term " << name;
  return 0;
}

std::vector<double> Ring(double open = 0.35) { return std::vector<double>(16, open); }

TEST(MobileVeto, ForwardIntoSomethingAheadIsReplacedByStopAndTurnToTheFreerSide) {
  std::vector<double> ir = Ring();
  ir[0] = 0.05;  // straight ahead
  ir[1] = 0.10;  // 22.5 deg left
  ir[15] = 0.30; // 22.5 deg right
  ir[4] = 0.05;  // hard left: the right is freer
  const VetoedAction a = ApplyVeto(0.3, 0.2, ir, 0.2, IrRingConfig{}, MobileDriveConfig{});
  EXPECT_TRUE(a.vetoed);
  EXPECT_DOUBLE_EQ(a.T, 0.0);
  EXPECT_LT(a.R, 0.0);  // clockwise: to the right
}

TEST(MobileVeto, ActionsAwayFromTheObstacleOrAtRestAreKept) {
  std::vector<double> ir = Ring();
  ir[0] = 0.05;
  const IrRingConfig ring;
  const MobileDriveConfig drive;
  EXPECT_FALSE(ApplyVeto(-0.2, 0.0, ir, 0.0, ring, drive).vetoed);  // reversing away
  EXPECT_FALSE(ApplyVeto(0.0, 0.5, ir, 0.0, ring, drive).vetoed);   // turning on the spot
  const VetoedAction kept = ApplyVeto(0.3, 0.1, Ring(), 0.3, ring, drive);
  EXPECT_FALSE(kept.vetoed);
  EXPECT_DOUBLE_EQ(kept.T, 0.3);
  EXPECT_DOUBLE_EQ(kept.R, 0.1);
}

TEST(MobileVeto, TheStoppingDistanceAtTheMeasuredSpeedCounts) {
  std::vector<double> ir = Ring();
  ir[0] = 0.2;  // beyond the 0.12 m veto distance
  const IrRingConfig ring;
  const MobileDriveConfig drive;  // 0.4 m/s^2: from 0.4 m/s it needs 0.2 m
  EXPECT_FALSE(ApplyVeto(0.3, 0.0, ir, 0.05, ring, drive).vetoed);
  EXPECT_TRUE(ApplyVeto(0.3, 0.0, ir, 0.4, ring, drive).vetoed);
}

TEST(MobileRewards, WanderingPaysForCarpetNearbyForwardSpeedAndSmoothness) {
  const MobileRewardWeights w;  // carpet 1, forward 1, smooth 0.5
  perception::CarpetGrid all_carpet{};
  EXPECT_DOUBLE_EQ(Term(WanderRewardTerms(all_carpet, 0.5, 0.0, 0.5, 0.0, w), "carpet"), 0.0);
  perception::CarpetGrid near{}, far{};
  for (int c = 0; c < 7; ++c) {
    perception::At(near, 4, c) = 1.0;  // an obstacle filling the bottom row
    perception::At(far, 0, c) = 1.0;   // ... or the top row
  }
  const double near_term = Term(WanderRewardTerms(near, 0, 0, 0, 0, w), "carpet");
  const double far_term = Term(WanderRewardTerms(far, 0, 0, 0, 0, w), "carpet");
  EXPECT_LT(near_term, far_term);                 // nearer rows weigh more
  EXPECT_DOUBLE_EQ(near_term, -5.0 * 7 / (7 * 15.0));  // row 4 weighs 5 of 1+..+5 per column
  EXPECT_DOUBLE_EQ(far_term, -1.0 * 7 / (7 * 15.0));
  const auto terms = WanderRewardTerms(all_carpet, 0.5, 0.1, 0.8, -0.2, w);
  EXPECT_DOUBLE_EQ(Term(terms, "forward"), 0.5);
  EXPECT_DOUBLE_EQ(Term(terms, "smooth"), -0.5 * (0.3 * 0.3 + 0.3 * 0.3));
  EXPECT_DOUBLE_EQ(Term(WanderRewardTerms(all_carpet, -0.5, 0, -0.5, 0, w), "forward"), -0.5);
}

TEST(MobileRewards, ServoingPaysForPixelErrorEnergyAndSmoothness) {
  MobileRewardWeights w;
  w.position = 1.0;
  w.energy = 0.1;
  w.servo_smooth = 0.2;
  const auto terms = ServoRewardTerms(0.3, -0.4, 0.2, 0.0, 0.5, 0.5, w);
  EXPECT_DOUBLE_EQ(Term(terms, "position"), -(0.09 + 0.16));
  EXPECT_DOUBLE_EQ(Term(terms, "energy"), -0.1 * (0.25 + 0.25));
  EXPECT_DOUBLE_EQ(Term(terms, "servo_smooth"), -0.2 * (0.09 + 0.25));
  EXPECT_DOUBLE_EQ(Sum(terms), -(0.25) - 0.05 - 0.2 * 0.34);
}

}  // namespace
}  // namespace pursuit::sim
