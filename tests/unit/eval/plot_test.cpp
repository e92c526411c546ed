#include "pursuit/eval/plot.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace pursuit::eval {
namespace {

int CountColour(const cv::Mat& img, const cv::Scalar& colour, cv::Rect region = {}) {
  if (region.area() == 0) region = cv::Rect(0, 0, img.cols, img.rows);
  const cv::Vec3b c(static_cast<uint8_t>(colour[0]), static_cast<uint8_t>(colour[1]),
                    static_cast<uint8_t>(colour[2]));
  int count = 0;
  for (int i = region.y; i < region.y + region.height; ++i) {
    for (int j = region.x; j < region.x + region.width; ++j) count += img.at<cv::Vec3b>(i, j) == c;
  }
  return count;
}

int CountNonWhite(const cv::Mat& img) {
  int count = 0;
  for (int i = 0; i < img.rows; ++i) {
    for (int j = 0; j < img.cols; ++j) count += img.at<cv::Vec3b>(i, j) != cv::Vec3b(255, 255, 255);
  }
  return count;
}

Series Sine(const std::string& name, cv::Scalar colour, double phase) {
  Series s;
  s.name = name;
  s.color = colour;
  for (int i = 0; i < 200; ++i) {
    s.x.push_back(i / 15.0);
    s.y.push_back(std::sin(i / 15.0 + phase) * 3.0);
  }
  return s;
}

TEST(Plot, RendersSeriesInTheirColours) {
  const PlotSpec spec{"Pursuit", "time (s)", "angle (rad)", 900, 360};
  const cv::Scalar blue(200, 60, 20);
  const cv::Scalar red(30, 30, 220);
  const cv::Mat img = RenderPlot(spec, {Sine("target", blue, 0.0), Sine("camera", red, -0.5)});
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.cols, 900);
  EXPECT_EQ(img.rows, 360);
  EXPECT_GT(CountColour(img, blue), 200);
  EXPECT_GT(CountColour(img, red), 200);
  EXPECT_EQ(img.at<cv::Vec3b>(2, 2), cv::Vec3b(255, 255, 255));  // background
  EXPECT_GT(CountColour(img, cv::Scalar(0, 0, 0)), 500);         // axes and text
}

TEST(Plot, HandlesEmptyConstantAndNaN) {
  const PlotSpec spec{"empty", "x", "y", 400, 300};
  EXPECT_GT(CountNonWhite(RenderPlot(spec, {})), 0);  // axes still drawn
  EXPECT_NO_THROW(RenderPlot(spec, {Series{"none", {}, {}, {0, 0, 255}}}));

  Series flat{"flat", {0, 1, 2, 3}, {5, 5, 5, 5}, {0, 160, 0}};
  EXPECT_GT(CountColour(RenderPlot(spec, {flat}), flat.color), 20);
  Series single{"one", {2.0}, {1.0}, {0, 160, 0}};
  EXPECT_GT(CountColour(RenderPlot(spec, {single}), single.color), 5);

  // A NaN breaks the line: no series colour in the column of the missing point.
  Series gap{"", {0, 1, 2, 3, 4}, {0, 1, std::nan(""), 1, 0}, {0, 160, 0}};
  const cv::Mat img = RenderPlot(spec, {gap});
  EXPECT_GT(CountColour(img, gap.color), 20);
  // Plot box is x in [80, 380); x = 2 of [0, 4] maps to the middle column, 229.5.
  EXPECT_EQ(CountColour(img, gap.color, cv::Rect(222, 0, 16, img.rows)), 0);
  gap.y[2] = 1.0;
  EXPECT_GT(CountColour(RenderPlot(spec, {gap}), gap.color, cv::Rect(222, 0, 16, 300)), 0);
}

TEST(Plot, RejectsBadInput) {
  EXPECT_THROW(RenderPlot(PlotSpec{"t", "x", "y", 50, 40}, {}), std::invalid_argument);
  EXPECT_THROW(RenderPlot(PlotSpec{}, {Series{"bad", {1, 2}, {1}, {0, 0, 0}}}),
               std::invalid_argument);
}

TEST(Plot, WritesPngThatReadsBack) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("pursuit_plot_test_" + std::to_string(::testing::UnitTest::GetInstance()
                                                               ->random_seed()) +
                     ".png");
  const PlotSpec spec{"written", "t", "v", 640, 300};
  const cv::Scalar colour(200, 60, 20);
  WritePlotPng(path.string(), spec, {Sine("s", colour, 0.0)});
  const cv::Mat back = cv::imread(path.string(), cv::IMREAD_COLOR);
  std::filesystem::remove(path);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.cols, 640);
  EXPECT_EQ(back.rows, 300);
  EXPECT_GT(CountColour(back, colour), 100);  // PNG is lossless
}

TEST(Plot, UnwritablePathThrowsNamingIt) {
  const std::string path = "/nonexistent_pursuit_dir/sub/plot.png";
  try {
    WritePlotPng(path, PlotSpec{}, {});
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(WritePlotPng("/tmp/pursuit_plot_no_extension", PlotSpec{}, {}),
               std::runtime_error);
}

}  // namespace
}  // namespace pursuit::eval
