// What the mobile robot's tracker holds on synthetic frames: an object lying on the carpet is
// acquired and kept; once something stands up through the carpet above it (a pillar's or the
// pot's body, a wall's end), it is dropped, unless the "carpet above" test is off.
#include "pursuit/robots/mobile/mobile_features.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <array>

namespace pursuit::perception {
namespace {

// 112 x 80 carpet with a fine checker texture.
cv::Mat Carpet() {
  cv::Mat image(80, 112, CV_8UC3);
  for (int v = 0; v < 80; ++v) {
    for (int u = 0; u < 112; ++u) {
      const int grain = ((u / 2 + v / 2) % 2) ? 6 : -6;
      image.at<cv::Vec3b>(v, u) = cv::Vec3b(150 + grain, 120 + grain, 110 + grain);
    }
  }
  return image;
}

const cv::Scalar kObject(30, 140, 240);
const std::array<double, 4> kStill{0.0, 0.0, 0.0, 0.0};

// A 12 x 12 object in the middle of the grid cell at row 2, column 3 (centre 56, 40).
cv::Mat WithObject() {
  cv::Mat image = Carpet();
  cv::rectangle(image, cv::Rect(50, 34, 12, 12), kObject, cv::FILLED);
  return image;
}

// The same, with a pillar-like strip standing from the top of the image down to the object.
cv::Mat WithSomethingStandingAboveIt() {
  cv::Mat image = WithObject();
  cv::rectangle(image, cv::Rect(52, 0, 8, 36), cv::Scalar(60, 60, 60), cv::FILLED);
  return image;
}

TEST(MobileFeatures, AnObjectOnTheCarpetIsAcquiredAndKept) {
  MobileFeatureExtractor features({});
  const MobileFeatures first = features.Process(WithObject(), kStill);
  ASSERT_TRUE(first.tracking);
  EXPECT_NEAR(first.target_u, 55.5, 1.0);
  EXPECT_NEAR(first.target_v, 39.5, 1.0);
  EXPECT_TRUE(features.Process(WithObject(), kStill).tracking);
}

TEST(MobileFeatures, ATrackedTargetWithNoCarpetAboveItIsDropped) {
  MobileFeatureExtractor features({});
  ASSERT_TRUE(features.Process(WithObject(), kStill).tracking);
  const MobileFeatures standing = features.Process(WithSomethingStandingAboveIt(), kStill);
  EXPECT_FALSE(standing.tracking);

  // With the test off only the ring's 75 % applies, which a strip through its top side passes.
  MobileFeatureConfig off;
  off.above_carpet_frac = 0.0;
  MobileFeatureExtractor without(off);
  ASSERT_TRUE(without.Process(WithObject(), kStill).tracking);
  EXPECT_TRUE(without.Process(WithSomethingStandingAboveIt(), kStill).tracking);
}

}  // namespace
}  // namespace pursuit::perception
