// Slithering gait (seed 002 eqs. 3.1-3.3 with the README's corrections) against hand-computed
// values (python: a = pi/3, omega = 2.95 pi, t = 1 s, ramp = 1 - e^{-0.3}).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "pursuit/robots/snake/snake_gait.hpp"

namespace pursuit::sim {
namespace {

SlitheringGaitConfig NoHeadCorrection() {
  SlitheringGaitConfig c;
  c.head_correction = SnakeHeadCorrection::kNone;
  return c;
}

TEST(SnakeGait, AmplitudeUsesCorrectedLinearReduction) {
  const SlitheringGaitConfig c;
  // A_i = a * (i * y / K + z), a = 60 deg, y = z = 0.5, K = 8.
  EXPECT_NEAR(GaitAmplitude(c, 0, 8), 0.5235987755982988, 1e-12);  // a / 2 at the head
  EXPECT_NEAR(GaitAmplitude(c, 3, 8), 0.7199483164476609, 1e-12);
  EXPECT_NEAR(GaitAmplitude(c, 7, 8), 0.9817477042468102, 1e-12);  // largest at the tail
  SlitheringGaitConfig off = c;
  off.reduction_y = 0.0;
  off.reduction_z = 1.0;  // disables the reduction
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(GaitAmplitude(off, i, 8), std::numbers::pi / 3, 1e-12);
}

TEST(SnakeGait, BiasReadingIsModuleLengthOverRadius) {
  const SlitheringGaitConfig c;  // m = 0.35, clamp radius 0.5
  EXPECT_EQ(GaitBiasOffset(c, 0.0), 0.0);
  EXPECT_NEAR(GaitBiasOffset(c, 1.0), 0.35, 1e-12);
  EXPECT_NEAR(GaitBiasOffset(c, -2.0), -0.175, 1e-12);
  EXPECT_NEAR(GaitBiasOffset(c, 10.0), 0.035, 1e-12);
  EXPECT_NEAR(GaitBiasOffset(c, 0.5), 0.7, 1e-12);    // the largest offset
  EXPECT_NEAR(GaitBiasOffset(c, 0.25), 0.35, 1e-12);  // linear ramp to 0 below 0.5
  EXPECT_NEAR(GaitBiasOffset(c, -0.25), -0.35, 1e-12);
  EXPECT_NEAR(GaitBiasOffset(c, 0.4999999), GaitBiasOffset(c, 0.5), 1e-6);  // continuous
}

TEST(SnakeGait, AnglesMatchHandComputedValues) {
  const SlitheringGaitConfig c = NoHeadCorrection();
  const double omega = 2.95 * std::numbers::pi;
  std::vector<double> theta(8);
  GaitAngles(c, 1.0, omega * 1.0, GaitCommand{}, theta);
  const double expected[8] = {-0.1340364807161332, -0.0547122749983675, 0.10675418423031353,
                              0.18430016098468316, 0.07294969999782352, -0.13878043949940758,
                              -0.2345638412532331, -0.09118712499727942};
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(theta[i], expected[i], 1e-12) << "joint " << i;

  GaitCommand biased;
  biased.bias = 1.0;  // offset 0.35 rad
  GaitAngles(c, 1.0, omega, biased, theta);
  EXPECT_NEAR(theta[3], 0.2750137837460819, 1e-12);
  EXPECT_NEAR(theta[7], -0.00047350223588068276, 1e-12);

  // Smoothness: everything is 0 at t = 0.
  GaitAngles(c, 0.0, 0.0, biased, theta);
  for (double v : theta) EXPECT_EQ(v, 0.0);
}

TEST(SnakeGait, HeadCorrectionSetsJointZero) {
  SlitheringGaitConfig c;  // kBodyMeanHeading
  const double omega = 2.95 * std::numbers::pi;
  GaitCommand biased;
  biased.bias = 1.0;
  std::vector<double> theta(8);
  GaitAngles(c, 1.0, omega, biased, theta);
  EXPECT_NEAR(theta[0], -0.3792705120781518, 1e-12);  // -sum_{i>=1} (8 - i) theta_i / 8
  EXPECT_NEAR(theta[3], 0.2750137837460819, 1e-12);   // the others are unchanged
  c.head_correction = SnakeHeadCorrection::kJointMean;
  GaitAngles(c, 1.0, omega, biased, theta);
  double sum = 0.0;
  for (int i = 1; i < 8; ++i) sum += theta[i];
  EXPECT_NEAR(theta[0], -sum / 7.0, 1e-12);
}

TEST(SnakeGait, ClockIntegratesPhaseAcrossFrequencyChanges) {
  SlitheringGait gait(NoHeadCorrection(), 8);
  std::vector<double> theta(8);
  for (int k = 0; k < 80; ++k) gait.Advance(0.0125, GaitCommand{}, theta);
  EXPECT_NEAR(gait.Time(), 1.0, 1e-12);
  EXPECT_NEAR(gait.Phase(), 2.95 * std::numbers::pi, 1e-9);
  EXPECT_NEAR(theta[3], 0.18430016098468316, 1e-9);  // the same as the closed form at t = 1 s
  GaitCommand slow;
  slow.frequency_scale = 0.5;
  const double before = gait.Phase();
  gait.Advance(0.1, slow, theta);
  EXPECT_NEAR(gait.Phase() - before, 0.5 * 2.95 * std::numbers::pi * 0.1, 1e-12);
  gait.Reset();
  EXPECT_EQ(gait.Time(), 0.0);
  EXPECT_EQ(gait.Phase(), 0.0);
}

}  // namespace
}  // namespace pursuit::sim
