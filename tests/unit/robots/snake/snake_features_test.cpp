// Snake observation (seed 002 §4.1.3): one-hot red pixels of the horizon-adjacent row plus the
// proprioception, 49 values.

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <limits>
#include <stdexcept>
#include <vector>

#include "pursuit/robots/snake/snake_features.hpp"

namespace pursuit::perception {
namespace {

// Sky above row 16, grey-green ground from row 16 down (BGR), as the simulator renders it.
cv::Mat Scene() {
  cv::Mat image(32, 32, CV_8UC3, cv::Scalar(230, 170, 120));
  image.rowRange(16, 32).setTo(cv::Scalar(95, 120, 105));
  return image;
}

TEST(SnakeFeatures, OneHotMarksRedPixelsOfRow15) {
  cv::Mat image = Scene();
  image.at<cv::Vec3b>(15, 10) = cv::Vec3b(20, 25, 230);   // bright red
  image.at<cv::Vec3b>(15, 11) = cv::Vec3b(12, 15, 138);   // shaded red
  image.at<cv::Vec3b>(15, 20) = cv::Vec3b(0, 160, 255);   // orange: R < 2 G
  image.at<cv::Vec3b>(15, 21) = cv::Vec3b(10, 10, 90);    // too dark
  image.at<cv::Vec3b>(15, 22) = cv::Vec3b(200, 60, 255);  // magenta: R < 2 B
  image.at<cv::Vec3b>(14, 5) = cv::Vec3b(20, 25, 230);    // red, but in another row
  image.at<cv::Vec3b>(16, 6) = cv::Vec3b(20, 25, 230);
  const std::vector<float> hot = RedRowOneHot(image);
  ASSERT_EQ(hot.size(), 32U);
  for (int c = 0; c < 32; ++c) EXPECT_EQ(hot[c], (c == 10 || c == 11) ? 1.0F : 0.0F) << c;
  SnakeFeatureConfig other;
  other.row = 14;
  const std::vector<float> row14 = RedRowOneHot(image, other);
  for (int c = 0; c < 32; ++c) EXPECT_EQ(row14[c], c == 5 ? 1.0F : 0.0F) << c;
}

TEST(SnakeFeatures, ObservationIs49Values) {
  cv::Mat image = Scene();
  image.at<cv::Vec3b>(15, 16) = cv::Vec3b(20, 25, 230);
  std::vector<double> proprioception(17);
  for (int k = 0; k < 17; ++k) proprioception[k] = 0.1 * k - 0.5;
  const std::vector<float> obs = SnakeObservation(image, proprioception);
  ASSERT_EQ(obs.size(), 49U);
  for (int c = 0; c < 32; ++c) EXPECT_EQ(obs[c], c == 16 ? 1.0F : 0.0F);
  for (int k = 0; k < 17; ++k) EXPECT_FLOAT_EQ(obs[32 + k], static_cast<float>(0.1 * k - 0.5));
}

TEST(SnakeFeatures, BadInputThrows) {
  const std::vector<double> proprioception(17, 0.0);
  EXPECT_THROW(SnakeObservation(cv::Mat(32, 32, CV_8UC1, cv::Scalar(0)), proprioception),
               std::invalid_argument);
  EXPECT_THROW(SnakeObservation(cv::Mat(), proprioception), std::invalid_argument);
  SnakeFeatureConfig outside;
  outside.row = 32;
  EXPECT_THROW(RedRowOneHot(Scene(), outside), std::invalid_argument);
  std::vector<double> nan = proprioception;
  nan[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SnakeObservation(Scene(), nan), std::invalid_argument);
}

}  // namespace
}  // namespace pursuit::perception
