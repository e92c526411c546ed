// The snake's ray-cast vision sensor on known scenes: a sphere straight ahead is centred and red,
// a sphere behind or beyond the far clip is not drawn, sky above the horizon, ground below.

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <array>
#include <cmath>
#include <numbers>

#include "pursuit/robots/snake/snake_config.hpp"
#include "pursuit/robots/snake/snake_env.hpp"
#include "snake_camera.hpp"

namespace pursuit::sim {
namespace {

bool IsRed(const cv::Vec3b& bgr) {
  return bgr[2] >= 100 && bgr[2] >= 2 * bgr[1] && bgr[2] >= 2 * bgr[0];
}

// The head link at rest at the origin, looking along +x (camera at (0.175, 0, 0.1)).
SnakePose LevelHead(double yaw = 0.0) {
  SnakePose pose;
  pose.position = {0.0, 0.0, 0.075};
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  pose.rotation = {c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0};
  return pose;
}

struct RedStats {
  int count = 0;
  double mean_col = 0.0;
  bool row15 = false;
};

RedStats Red(const cv::Mat& image) {
  RedStats s;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      if (IsRed(image.at<cv::Vec3b>(r, c))) {
        ++s.count;
        s.mean_col += c + 0.5;
        if (r == 15) s.row15 = true;
      }
    }
  }
  if (s.count > 0) s.mean_col /= s.count;
  return s;
}

cv::Mat Render(const std::array<double, 3>& target, double yaw = 0.0) {
  const SnakeCameraConfig config;
  SnakeCamera camera(config, 0.5);
  cv::Mat image;
  camera.Render(LevelHead(yaw), target, image);
  return image;
}

TEST(SnakeRender, SphereAheadIsCentred) {
  const cv::Mat image = Render({6.0, 0.0, 0.5});
  EXPECT_EQ(image.type(), CV_8UC3);
  EXPECT_EQ(image.rows, 32);
  EXPECT_EQ(image.cols, 32);
  const RedStats s = Red(image);
  EXPECT_GE(s.count, 4);  // about 3 px wide and 3 rows high at 6 m
  EXPECT_NEAR(s.mean_col, 16.0, 0.5);
  EXPECT_TRUE(s.row15);  // the horizon-adjacent row perception reads
  // 9.5 deg wide at 6 m: 2 * atan(0.5 / 6) * f, f = 16 px
  int row15 = 0;
  for (int c = 0; c < 32; ++c) row15 += IsRed(image.at<cv::Vec3b>(15, c)) ? 1 : 0;
  EXPECT_GE(row15, 2);
  EXPECT_LE(row15, 4);
  // Sky at the top, ground at the bottom, in the configured colours (BGR).
  const SnakeCameraConfig config;
  EXPECT_EQ(image.at<cv::Vec3b>(0, 0), cv::Vec3b(config.sky_rgb[2], config.sky_rgb[1],
                                                 config.sky_rgb[0]));
  EXPECT_EQ(image.at<cv::Vec3b>(31, 0), cv::Vec3b(config.ground_rgb[2], config.ground_rgb[1],
                                                  config.ground_rgb[0]));
  EXPECT_EQ(image.at<cv::Vec3b>(15, 0), image.at<cv::Vec3b>(0, 0));  // row 15 never shows ground
}

TEST(SnakeRender, SphereToTheLeftAppearsLeft) {
  const double bearing = 30.0 * std::numbers::pi / 180.0;
  const RedStats s = Red(Render({8.0 * std::cos(bearing), 8.0 * std::sin(bearing), 0.5}));
  ASSERT_GT(s.count, 0);
  EXPECT_NEAR(s.mean_col, 16.0 - 16.0 * std::tan(bearing), 1.0);
  // Turning the head towards it centres it.
  EXPECT_NEAR(Red(Render({8.0 * std::cos(bearing), 8.0 * std::sin(bearing), 0.5}, bearing))
                  .mean_col,
              16.0, 0.5);
}

TEST(SnakeRender, SphereBehindOrBeyondFarClipIsNotDrawn) {
  EXPECT_EQ(Red(Render({-6.0, 0.0, 0.5})).count, 0);
  EXPECT_GT(Red(Render({14.5, 0.0, 0.5})).count, 0);
  EXPECT_TRUE(Red(Render({14.5, 0.0, 0.5})).row15);  // still seen in row 15 near the far clip
  EXPECT_EQ(Red(Render({16.0, 0.0, 0.5})).count, 0);
}

TEST(SnakeRender, EnvImageAtResetShowsTargetAhead) {
  SnakeEnv env(DefaultSnakeScenario("snake/train"));
  const RedStats s = Red(env.Reading().image);
  EXPECT_GT(s.count, 0);
  EXPECT_NEAR(s.mean_col, 16.0, 0.5);
  EXPECT_TRUE(s.row15);
}

}  // namespace
}  // namespace pursuit::sim
