// The camera image: geometry of the bullseyes, the board, noise and determinism (its cost per
// frame: tests/bench/sim_step_bench.cpp).

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <vector>

#include "pursuit/robots/head/head_env.hpp"
#include "../sim_test_util.hpp"

namespace pursuit::sim {
namespace {

using testing::FindBullseye;
using testing::Step;
using testing::Truth;

// The true centre of the moving target in pixel-index coordinates (y from the target's height).
cv::Point2d TrueCentre(const HeadEnv& env, double y_m, double depth_m) {
  const auto& cam = env.Config().camera;
  const double f = env.FocalLengthPx();
  return {cam.width / 2.0 + Truth(env, "target_x_px") - 0.5,
          cam.height / 2.0 - f * y_m / depth_m - 0.5};
}

TEST(HeadRender, ImageFormat) {
  HeadEnv env(DefaultHeadScenario("head/swing"));
  const cv::Mat& image = env.Reading().image;
  EXPECT_EQ(image.type(), CV_8UC1);
  EXPECT_EQ(image.cols, 160);
  EXPECT_EQ(image.rows, 120);
  cv::Scalar mean;
  cv::Scalar stddev;
  cv::meanStdDev(image, mean, stddev);
  EXPECT_NEAR(mean[0], 128.0, 25.0);
  EXPECT_GT(stddev[0], 15.0);  // textured, not flat
}

TEST(HeadRender, HandTargetAppearsWhereGroundTruthSays) {
  HeadScenarioConfig c = DefaultHeadScenario("head/static");  // with image noise
  c.hand.bearings_deg = {-12.0, -4.0, 3.0, 9.5, 17.0};
  c.hand.shuffle = false;
  c.hand.height_m = 0.03;
  c.hand.hold_s = 1.0 / 15.0;  // a new position every step
  HeadEnv env(c);
  env.Reset(3);
  const double radius = env.FocalLengthPx() * c.target_radius_m / c.hand.distance_m;
  for (size_t k = 0; k < c.hand.bearings_deg.size(); ++k) {
    if (k > 0) Step(env, 0.6);  // the camera turns as well
    // The hand target's depth along the optical axis: distance / cos(bearing) * cos(bearing - angle).
    const double b = Truth(env, "target_bearing_rad");
    const double depth = c.hand.distance_m / std::cos(b) * std::cos(b - Truth(env, "joint_angle_rad"));
    const cv::Point2d truth = TrueCentre(env, c.hand.height_m, depth);
    const auto found = FindBullseye(env.Reading().image, radius);
    EXPECT_GT(found.score, 0.6);
    EXPECT_NEAR(found.x, truth.x, 1.5) << "position " << k;
    EXPECT_NEAR(found.y, truth.y, 1.5) << "position " << k;
    EXPECT_EQ(Truth(env, "in_view"), 1.0);
  }
}

TEST(HeadRender, PendulumAppearsWhereGroundTruthSays) {
  HeadScenarioConfig c = DefaultHeadScenario("head/swing");
  c.pendulum.amplitude_min_deg = c.pendulum.amplitude_max_deg = 7.0;
  HeadEnv env(c);
  env.Reset(11);
  const double radius = env.FocalLengthPx() * c.target_radius_m / c.pendulum.distance_m;
  int checked = 0;
  for (int k = 0; k < 40; ++k) {
    Step(env, 0.0);
    if (std::abs(Truth(env, "target_x_px")) > 65.0) continue;
    const auto found = FindBullseye(env.Reading().image, radius);
    // The bob rises by l(1 - cos(phi)) as it swings out; the camera stays at angle 0.
    const double bob_x = c.pendulum.distance_m * std::tan(Truth(env, "target_bearing_rad"));
    const double phi = std::asin(bob_x / c.pendulum.length_m);
    const double bob_y = c.pendulum.length_m * (1.0 - std::cos(phi));
    EXPECT_NEAR(found.x, 80.0 + Truth(env, "target_x_px") - 0.5, 1.5) << "step " << k;
    EXPECT_NEAR(found.y, 59.5 - env.FocalLengthPx() * bob_y / c.pendulum.distance_m, 1.5)
        << "step " << k;
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(HeadRender, BoardBullseyeIsOnTheBoard) {
  HeadScenarioConfig c = DefaultHeadScenario("head/static");
  c.camera.noise_std = 0.0;
  c.board.target_bearings_deg = {6.0};
  c.hand.bearings_deg = {-20.0};
  HeadEnv env(c);
  const double f = env.FocalLengthPx();
  const double radius = f * c.target_radius_m / c.board.distance_m;
  const auto found = FindBullseye(env.Reading().image, radius);
  EXPECT_NEAR(found.x, 80.0 + f * std::tan(6.0 * M_PI / 180.0) - 0.5, 1.0);
  EXPECT_NEAR(found.y, 59.5, 1.0);
  // Turn the camera: the printed bullseye moves left by f*tan(6deg - angle).
  for (int k = 0; k < 3; ++k) Step(env, 1.0);
  const double angle = Truth(env, "joint_angle_rad");
  const auto moved = FindBullseye(env.Reading().image, radius);
  EXPECT_NEAR(moved.x, 80.0 + f * std::tan(6.0 * M_PI / 180.0 - angle) - 0.5, 1.0);
}

TEST(HeadRender, SameSeedSameImagesOtherSeedOtherImages) {
  const HeadScenarioConfig c = DefaultHeadScenario("head/swing");
  HeadEnv a(c);
  HeadEnv b(c);
  a.Reset(42);
  b.Reset(42);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(cv::norm(a.Reading().image, b.Reading().image, cv::NORM_INF), 0.0) << k;
    Step(a, 0.3 * k);
    Step(b, 0.3 * k);
  }
  b.Reset(43);
  a.Reset(42);
  EXPECT_GT(cv::norm(a.Reading().image, b.Reading().image, cv::NORM_L1), 0.0);
}

TEST(HeadRender, BoardIsTheSameEveryEpisode) {
  HeadScenarioConfig c = DefaultHeadScenario("head/static");
  c.camera.noise_std = 0.0;
  c.hand.shuffle = false;
  HeadEnv env(c);
  env.Reset(1);
  const cv::Mat first = env.Reading().image.clone();
  env.Reset(2);
  EXPECT_EQ(cv::norm(first, env.Reading().image, cv::NORM_INF), 0.0);
}

TEST(HeadRender, NoiseHasTheConfiguredSpread) {
  HeadScenarioConfig c = DefaultHeadScenario("head/static");
  c.hand.shuffle = false;
  c.camera.noise_std = 0.0;
  HeadEnv clean(c);
  c.camera.noise_std = 6.0;
  HeadEnv noisy(c);
  cv::Mat diff;
  clean.Reading().image.convertTo(diff, CV_32F);
  cv::Mat noisy_f;
  noisy.Reading().image.convertTo(noisy_f, CV_32F);
  cv::Scalar mean;
  cv::Scalar stddev;
  cv::meanStdDev(noisy_f - diff, mean, stddev);
  EXPECT_NEAR(mean[0], 0.0, 0.3);
  EXPECT_NEAR(stddev[0], 6.0, 0.5);
}

}  // namespace
}  // namespace pursuit::sim
