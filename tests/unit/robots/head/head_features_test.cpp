#include "pursuit/robots/head/head_features.hpp"

#include <gtest/gtest.h>

#include "../../perception/scene.hpp"

namespace pursuit::perception {
namespace {

using testing::Frame;
using testing::Target;

constexpr int kCols = 160;
constexpr int kRows = 120;
constexpr double kCentreX = (kCols - 1) / 2.0;  // 79.5

TEST(HeadFeatures, PositionRelativeToCentreAndOffset) {
  HeadFeatureExtractor centred(HeadFeatureConfig{});
  HeadFeatures f = centred.Process(Frame(kCols, kRows, {Target{kCentreX, 60.0, 16}}, 1));
  ASSERT_TRUE(f.visible);
  EXPECT_NEAR(f.x_px, 0.0, 0.5);
  EXPECT_EQ(f.dx_pxps, 0.0);
  EXPECT_GT(f.score, 0.8);

  HeadFeatureConfig config;
  config.desired_x_offset_px = -10.0;
  HeadFeatureExtractor offset(config);
  f = offset.Process(Frame(kCols, kRows, {Target{kCentreX + 20.3, 60.0, 16}}, 2));
  ASSERT_TRUE(f.visible);
  EXPECT_NEAR(f.x_px, 30.3, 0.5);  // + is right of the desired position
}

TEST(HeadFeatures, VelocityFromConsecutiveFrames) {
  HeadFeatureConfig config;
  config.frame_rate_hz = 15.0;
  HeadFeatureExtractor extractor(config);
  const double speed_px_per_frame = 1.8;
  double x = 50.0;
  for (int t = 0; t < 20; ++t) {
    const HeadFeatures f = extractor.Process(Frame(kCols, kRows, {Target{x, 60.0, 16}}, 10 + t));
    ASSERT_TRUE(f.visible);
    EXPECT_NEAR(f.x_px, x - kCentreX, 0.5);
    if (t == 0) {
      EXPECT_EQ(f.dx_pxps, 0.0);
    } else {
      // Per-frame position errors of up to ~0.3 px each become up to ~9 px/s at 15 Hz.
      EXPECT_NEAR(f.dx_pxps, speed_px_per_frame * 15.0, 9.0) << t;
    }
    x += speed_px_per_frame;
  }
}

TEST(HeadFeatures, NotVisibleAndReacquisitionResetVelocity) {
  HeadFeatureExtractor extractor(HeadFeatureConfig{});
  ASSERT_TRUE(extractor.Process(Frame(kCols, kRows, {Target{40.0, 60.0, 16}}, 50)).visible);
  HeadFeatures f = extractor.Process(Frame(kCols, kRows, {Target{42.0, 60.0, 16}}, 51));
  ASSERT_TRUE(f.visible);
  EXPECT_NEAR(f.dx_pxps, 30.0, 9.0);
  // Jump far away: reacquired, so no velocity across the jump.
  f = extractor.Process(Frame(kCols, kRows, {Target{130.0, 60.0, 16}}, 52));
  ASSERT_TRUE(f.visible);
  EXPECT_EQ(f.dx_pxps, 0.0);
  f = extractor.Process(Frame(kCols, kRows, {Target{129.0, 60.0, 16}}, 53));
  EXPECT_NEAR(f.dx_pxps, -15.0, 9.0);
  // Lost.
  f = extractor.Process(Frame(kCols, kRows, {}, 54));
  EXPECT_FALSE(f.visible);
  EXPECT_EQ(f.x_px, 0.0);
  EXPECT_EQ(f.dx_pxps, 0.0);
  // Back: first frame has no velocity.
  f = extractor.Process(Frame(kCols, kRows, {Target{128.0, 60.0, 16}}, 55));
  ASSERT_TRUE(f.visible);
  EXPECT_EQ(f.dx_pxps, 0.0);
}

TEST(HeadFeatures, ResetStartsANewEpisode) {
  HeadFeatureExtractor extractor(HeadFeatureConfig{});
  ASSERT_TRUE(extractor.Process(Frame(kCols, kRows, {Target{60.0, 60.0, 16}}, 60)).visible);
  extractor.Reset();
  const HeadFeatures f = extractor.Process(Frame(kCols, kRows, {Target{62.0, 60.0, 16}}, 61));
  ASSERT_TRUE(f.visible);
  EXPECT_EQ(f.dx_pxps, 0.0);
}

}  // namespace
}  // namespace pursuit::perception
