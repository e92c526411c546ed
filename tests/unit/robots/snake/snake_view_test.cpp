#include "pursuit/robots/snake/snake_view.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace pursuit::eval {
namespace {

// Unique per process, so concurrent runs of the suite do not share files.
std::filesystem::path TempPath(const std::string& stem, const std::string& ext) {
  return std::filesystem::temp_directory_path() /
         ("pursuit_" + stem + "_" + std::to_string(::getpid()) + ext);
}

int CountColour(const cv::Mat& img, const cv::Scalar& colour) {
  const cv::Vec3b c(static_cast<uint8_t>(colour[0]), static_cast<uint8_t>(colour[1]),
                    static_cast<uint8_t>(colour[2]));
  int count = 0;
  for (int i = 0; i < img.rows; ++i) {
    for (int j = 0; j < img.cols; ++j) count += img.at<cv::Vec3b>(i, j) == c;
  }
  return count;
}

// Bounds of the pixels of one colour outside the legend, whose swatches repeat the path colours:
// the legend sits in the top-right corner of the plot box (box top 40 px, right margin 20 px),
// at most 230 px wide and 70 px high here.
cv::Rect ColourBounds(const cv::Mat& img, const cv::Scalar& colour) {
  cv::Mat mask;
  cv::inRange(img, colour, colour, mask);
  mask(cv::Rect(img.cols - 250, 0, 250, 120)).setTo(0);
  return cv::boundingRect(mask);
}

// An evaluation-like episode: the target goes 20 m along +x, turns 90 deg left and goes 10 m
// along +y; the head follows 4 m behind along the same path with a small sideways swing, the
// other links trail behind it 0.35 m apart.
std::vector<SnakeViewState> Episode(int steps = 400) {
  const auto along = [](double s) {
    return s <= 20.0 ? cv::Point2d(s, 0.0) : cv::Point2d(20.0, s - 20.0);
  };
  std::vector<SnakeViewState> out;
  for (int k = 0; k < steps; ++k) {
    const double s = 6.0 + 24.0 * k / (steps - 1);
    SnakeViewState state;
    state.target = along(s);
    for (int link = 0; link < 9; ++link) {
      const double sl = std::max(0.0, s - 4.0 - 0.35 * link);
      const cv::Point2d p = along(sl);
      const double swing = 0.2 * std::sin(0.8 * sl);
      state.links.push_back(sl <= 20.0 ? p + cv::Point2d(0, swing) : p + cv::Point2d(swing, 0));
    }
    out.push_back(state);
  }
  return out;
}

TEST(SnakeView, TrajectoryShowsBothPathsAndBodies) {
  const cv::Mat img = RenderSnakeTrajectory(Episode(), "eval scenario");
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_GE(img.cols, 300);
  EXPECT_LE(img.cols, 820 + 100);
  EXPECT_LE(img.rows, 620 + 100);
  EXPECT_GT(CountColour(img, kSnakeTargetPathBgr), 300);
  EXPECT_GT(CountColour(img, kSnakeHeadPathBgr), 300);
  EXPECT_GT(CountColour(img, kSnakeBodyBgr), 50);
  EXPECT_EQ(img.at<cv::Vec3b>(2, 2), cv::Vec3b(255, 255, 255));
  EXPECT_GT(CountColour(img, cv::Scalar(0, 0, 0)), 500);  // axes, ticks, labels
  // The L runs right (14 m, from x = 6) then up (10 m): the target path's pixels span more width
  // than height, in that ratio (equal aspect), and +y is up: the path's top is at its right end.
  const cv::Rect target = ColourBounds(img, kSnakeTargetPathBgr);
  EXPECT_NEAR(static_cast<double>(target.width) / target.height, 1.4, 0.1);
  cv::Mat right;
  cv::inRange(img(cv::Rect(target.x + target.width - 6, target.y, 6, 6)), kSnakeTargetPathBgr,
              kSnakeTargetPathBgr, right);
  EXPECT_GT(cv::countNonZero(right), 0);
}

TEST(SnakeView, EqualAspect) {
  // A circle of radius 10 m (target only, no body): as wide as high in pixels.
  std::vector<SnakeViewState> steps;
  for (int k = 0; k <= 360; ++k) {
    const double a = k * 3.14159265358979 / 180.0;
    steps.push_back({{}, {30.0 + 10.0 * std::cos(a), -5.0 + 10.0 * std::sin(a)}});
  }
  const cv::Mat img = RenderSnakeTrajectory(steps, "circle");
  const cv::Rect r = ColourBounds(img, kSnakeTargetPathBgr);
  EXPECT_GT(r.width, 300);
  // The instant dots (4 px radius, at 0, 72, ... deg) stick out of the 2 px line on one side.
  EXPECT_NEAR(r.width, r.height, 6);
  // A long thin path still gets a usable box (at least 300 px high) at the same scale: a 1 m
  // high zig-zag 50 m long is 1/50 as many pixels high as long.
  std::vector<SnakeViewState> line;
  for (int k = 0; k <= 100; ++k) line.push_back({{}, {0.5 * k, k % 2 == 0 ? 0.0 : 1.0}});
  const cv::Mat thin = RenderSnakeTrajectory(line, "line");
  EXPECT_GE(thin.rows, 300);
  const cv::Rect z = ColourBounds(thin, kSnakeTargetPathBgr);
  const double ppm = (z.width - 8) / 50.0;  // a dot at either end
  EXPECT_GT(ppm, 8.0);
  EXPECT_NEAR(z.height, ppm * 1.0, 8.0);
}

TEST(SnakeView, EmptyAndNonFiniteAreDrawn) {
  EXPECT_NO_THROW(RenderSnakeTrajectory({}, "empty"));
  std::vector<SnakeViewState> steps = Episode(50);
  steps[10].target = {std::nan(""), 0.0};
  steps[20].links.clear();
  const cv::Mat img = RenderSnakeTrajectory(steps, "gaps");
  EXPECT_GT(CountColour(img, kSnakeTargetPathBgr), 50);
}

TEST(SnakeView, WritesPngWithPathColours) {
  const auto path = TempPath("snake_trajectory", ".png");
  WriteSnakeTrajectoryPlot(path.string(), Episode(), "eval scenario");
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_GT(std::filesystem::file_size(path), 1000U);
  const cv::Mat back = cv::imread(path.string(), cv::IMREAD_COLOR);
  std::filesystem::remove(path);
  ASSERT_FALSE(back.empty());
  EXPECT_GT(CountColour(back, kSnakeTargetPathBgr), 300);  // PNG is lossless
  EXPECT_GT(CountColour(back, kSnakeHeadPathBgr), 300);
}

TEST(SnakeView, UnwritablePlotThrowsNamingPath) {
  const std::string path = "/nonexistent_pursuit_dir/sub/snake.png";
  try {
    WriteSnakeTrajectoryPlot(path, Episode(10), "t");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

bool HasWriterBackend(cv::VideoCaptureAPIs api) {
  const auto backends = cv::videoio_registry::getWriterBackends();
  return std::find(backends.begin(), backends.end(), api) != backends.end();
}

// Reads a video back: frame count by decoding every frame, the container's count, the size, and
// the middle frame.
struct ReadBack {
  int decoded = 0;
  double reported = -1.0;
  cv::Size size;
  cv::Mat middle;
};

ReadBack Read(const std::string& path, int middle_index) {
  ReadBack r;
  cv::VideoCapture capture(path);
  if (!capture.isOpened()) return r;
  r.reported = capture.get(cv::CAP_PROP_FRAME_COUNT);
  cv::Mat frame;
  while (capture.read(frame)) {
    if (r.decoded == 0) r.size = frame.size();
    if (r.decoded == middle_index) r.middle = frame.clone();
    ++r.decoded;
  }
  return r;
}

void ExpectNear(const cv::Vec3b& got, const cv::Vec3b& want, int tolerance, const char* what) {
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(got[c], want[c], tolerance) << what << " channel " << c;
  }
}

void WriteEpisode(SnakeVideoWriter& writer, int frames) {
  const std::vector<SnakeViewState> steps = Episode(frames);
  const cv::Mat sensor(32, 32, CV_8UC3, cv::Scalar(0, 200, 0));
  for (const auto& s : steps) writer.AddFrame(s, sensor);
}

TEST(SnakeVideo, AviReadsBackWithFrameCountAndSize) {
  if (!HasWriterBackend(cv::CAP_FFMPEG) && !HasWriterBackend(cv::CAP_OPENCV_MJPEG)) {
    GTEST_SKIP() << "no video writer backend at all (neither FFmpeg nor OpenCV's MJPEG)";
  }
  const auto path = TempPath("snake_video", ".avi");
  constexpr int kFrames = 25;
  constexpr int kPanel = 120;
  {
    SnakeVideoWriter writer(path.string(), 20.0, kPanel);
    EXPECT_EQ(writer.FrameSize(), cv::Size(2 * kPanel, kPanel + 36));
    WriteEpisode(writer, kFrames);
    EXPECT_EQ(writer.Frames(), kFrames);
    writer.Close();
    writer.Close();  // idempotent
    EXPECT_THROW(writer.AddFrame({}, cv::Mat()), std::logic_error);
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_GT(std::filesystem::file_size(path), 1000U);
  const ReadBack r = Read(path.string(), kFrames / 2);
  std::filesystem::remove(path);
  EXPECT_EQ(r.decoded, kFrames);
  EXPECT_DOUBLE_EQ(r.reported, kFrames);
  EXPECT_EQ(r.size, cv::Size(2 * kPanel, kPanel + 36));
  ASSERT_FALSE(r.middle.empty());
  // Sensor panel: the green 32x32 image scaled x3 into the middle of the right panel; the
  // letterbox around it is black. MJPEG is lossy: compare with a tolerance.
  ExpectNear(r.middle.at<cv::Vec3b>(kPanel / 2, kPanel + kPanel / 2), {0, 200, 0}, 40, "sensor");
  ExpectNear(r.middle.at<cv::Vec3b>(4, kPanel + 4), {0, 0, 0}, 40, "letterbox");
  // View panel: the target (4 m ahead of the head, 0.5 m radius = 5 px at 10 px/m) is a red disc
  // 40 px right of the head in the centre.
  ExpectNear(r.middle.at<cv::Vec3b>(kPanel / 2, kPanel / 2 + 40), {0, 0, 255}, 60, "target");
  ExpectNear(r.middle.at<cv::Vec3b>(10, 10), {255, 255, 255}, 40, "background");
}

TEST(SnakeVideo, Mp4ThroughFfmpeg) {
  if (!HasWriterBackend(cv::CAP_FFMPEG)) GTEST_SKIP() << "no FFmpeg writer backend";
  const auto path = TempPath("snake_video", ".mp4");
  {
    SnakeVideoWriter writer(path.string(), 20.0, 96);
    WriteEpisode(writer, 12);
  }  // the destructor closes
  const ReadBack r = Read(path.string(), 0);
  std::filesystem::remove(path);
  EXPECT_EQ(r.decoded, 12);
  EXPECT_EQ(r.size, cv::Size(192, 132));
}

TEST(SnakeVideo, BadArgumentsThrow) {
  const std::string path = "/nonexistent_pursuit_dir/sub/snake.avi";
  try {
    SnakeVideoWriter writer(path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  const auto ok = TempPath("snake_video_args", ".avi");
  EXPECT_THROW(SnakeVideoWriter(ok.string(), 0.0), std::invalid_argument);
  EXPECT_THROW(SnakeVideoWriter(ok.string(), 20.0, 10), std::invalid_argument);
  if (HasWriterBackend(cv::CAP_FFMPEG) || HasWriterBackend(cv::CAP_OPENCV_MJPEG)) {
    SnakeVideoWriter writer(ok.string(), 20.0, 96);
    EXPECT_THROW(writer.AddFrame({}, cv::Mat(32, 32, CV_32FC3)), std::invalid_argument);
    EXPECT_NO_THROW(writer.AddFrame({}, cv::Mat()));  // no body, no sensor: still a frame
    EXPECT_NO_THROW(writer.AddFrame({}, cv::Mat(32, 32, CV_8UC1, cv::Scalar(90))));
    EXPECT_EQ(writer.Frames(), 2);
  }
  std::filesystem::remove(ok);
}

}  // namespace
}  // namespace pursuit::eval
