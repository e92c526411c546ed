// The carpet grid on synthetic images, and its processing order: detection on the raw grid, then
// horizontal smoothing, the bottom-up constraint, smoothing between frames.
#include "pursuit/robots/mobile/carpet_grid.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace pursuit::perception {
namespace {

// A 112 x 80 "carpet" of a fixed colour with a fine checker texture, and cells painted over.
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
void Paint(cv::Mat& image, int row, int col, cv::Scalar bgr) {
  cv::rectangle(image, cv::Rect(col * 16, row * 16, 16, 16), bgr, cv::FILLED);
}
const cv::Scalar kObject(30, 140, 240);

TEST(CarpetGrid, PlainCarpetMatchesEverywhere) {
  const cv::Mat image = Carpet();
  const CarpetGrid g = RawCarpetGrid(image, CaptureCarpetTemplate(image), {});
  for (double c : g) EXPECT_LT(c, 0.05);
}

TEST(CarpetGrid, AnObjectSurroundedByCarpetIsATargetAndAWallIsNot) {
  cv::Mat image = Carpet();
  Paint(image, 2, 4, kObject);                 // surrounded by carpet
  for (int c = 0; c < 7; ++c) Paint(image, 0, c, cv::Scalar(175, 150, 140));  // a wall on top
  const CarpetGridConfig config;
  const CarpetGrid raw = RawCarpetGrid(image, CaptureCarpetTemplate(image), config);
  EXPECT_GT(At(raw, 2, 4), config.carpet_threshold);
  const auto targets = DetectTargets(raw, config);
  ASSERT_EQ(targets.size(), 1U);
  EXPECT_EQ(targets[0].row, 2);
  EXPECT_EQ(targets[0].col, 4);
  // Two non-carpet cells side by side: neither is surrounded by carpet.
  Paint(image, 2, 5, kObject);
  EXPECT_TRUE(DetectTargets(RawCarpetGrid(image, CaptureCarpetTemplate(image), config), config)
                  .empty());
}

TEST(CarpetGrid, HorizontalSmoothingMixesLeftAndRightNeighbours) {
  CarpetGrid g{};
  At(g, 1, 3) = 1.0;
  CarpetGridConfig config;
  config.horizontal_weight = 0.25;
  const CarpetGrid s = SmoothHorizontally(g, config);
  EXPECT_DOUBLE_EQ(At(s, 1, 3), 0.5);
  EXPECT_DOUBLE_EQ(At(s, 1, 2), 0.25);
  EXPECT_DOUBLE_EQ(At(s, 1, 4), 0.25);
  EXPECT_DOUBLE_EQ(At(s, 0, 3), 0.0);  // only along the row
}

TEST(CarpetGrid, ANonCarpetCellMakesEveryCellAboveItNonCarpet) {
  CarpetGrid g{};
  At(g, 3, 2) = 0.8;
  At(g, 1, 2) = 0.9;
  const CarpetGrid b = ApplyBottomUp(g, {});
  EXPECT_DOUBLE_EQ(At(b, 2, 2), 0.8);
  EXPECT_DOUBLE_EQ(At(b, 1, 2), 0.9);  // raised to at least, never lowered
  EXPECT_DOUBLE_EQ(At(b, 0, 2), 0.9);
  EXPECT_DOUBLE_EQ(At(b, 4, 2), 0.0);  // below stays
  EXPECT_DOUBLE_EQ(At(b, 0, 1), 0.0);  // other columns stay
}

TEST(CarpetGrid, TheProcessorDetectsBeforeSmoothingAndSmoothsBetweenFrames) {
  cv::Mat image = Carpet();
  Paint(image, 3, 3, kObject);
  CarpetGridConfig config;
  CarpetGridProcessor p(config);
  const auto first = p.Process(Carpet());  // the template comes from the first frame
  const auto second = p.Process(image);
  // Detected on the raw grid, although smoothing spreads the object into its neighbours and the
  // bottom-up constraint marks the cells above it.
  ASSERT_EQ(second.targets.size(), 1U);
  EXPECT_EQ(second.targets[0].row, 3);
  const CarpetGrid spatial = ApplyBottomUp(SmoothHorizontally(second.raw, config), config);
  EXPECT_GT(At(spatial, 0, 3), config.carpet_threshold);
  // Between frames: half the previous frame's processed grid, half this one's.
  for (int i = 0; i < kCarpetCells; ++i) {
    EXPECT_NEAR(second.processed[i], 0.5 * first.processed[i] + 0.5 * spatial[i], 1e-12);
  }
}

}  // namespace
}  // namespace pursuit::perception
