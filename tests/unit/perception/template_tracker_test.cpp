#include "pursuit/perception/template_tracker.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "pursuit/perception/bullseye.hpp"
#include "scene.hpp"

namespace pursuit::perception {
namespace {

using testing::Frame;
using testing::Target;

constexpr int kCols = 160;
constexpr int kRows = 120;

TemplateTracker MakeTracker(TrackerConfig config = {}) {
  return TemplateTracker(MakeBullseyeTemplate(16), config);
}

TEST(TemplateTracker, SubPixelAccuracyOnTexturedBackground) {
  const double positions[][2] = {{40.0, 30.0},  {80.3, 60.7},  {101.55, 44.2},
                                 {33.8, 90.45}, {120.1, 70.9}, {64.5, 64.5}};
  uint64_t seed = 1;
  for (const auto& p : positions) {
    TemplateTracker tracker = MakeTracker();
    const cv::Mat frame = Frame(kCols, kRows, {Target{p[0], p[1], 16}}, seed++);
    const TrackResult r = tracker.Track(frame);
    ASSERT_TRUE(r.found) << p[0] << "," << p[1];
    EXPECT_TRUE(r.reacquired);
    EXPECT_NEAR(r.x_px, p[0], 0.5);
    EXPECT_NEAR(r.y_px, p[1], 0.5);
    EXPECT_GT(r.score, 0.8);
  }
}

TEST(TemplateTracker, FollowsMovingTargetInWindow) {
  TemplateTracker tracker = MakeTracker();
  double x = 30.0;
  const double y = 55.3;
  for (int t = 0; t < 40; ++t) {
    const cv::Mat frame = Frame(kCols, kRows, {Target{x, y, 16}}, 100 + t);
    const TrackResult r = tracker.Track(frame);
    ASSERT_TRUE(r.found) << "frame " << t;
    EXPECT_EQ(r.reacquired, t == 0) << "frame " << t;
    EXPECT_NEAR(r.x_px, x, 0.5) << "frame " << t;
    EXPECT_NEAR(r.y_px, y, 0.5) << "frame " << t;
    x += 2.37;
  }
}

TEST(TemplateTracker, JumpOutsideWindowIsReacquired) {
  TemplateTracker tracker = MakeTracker();
  TrackResult r = tracker.Track(Frame(kCols, kRows, {Target{30.0, 30.0, 16}}, 7));
  ASSERT_TRUE(r.found);
  r = tracker.Track(Frame(kCols, kRows, {Target{31.0, 30.5, 16}}, 8));
  ASSERT_TRUE(r.found);
  EXPECT_FALSE(r.reacquired);
  r = tracker.Track(Frame(kCols, kRows, {Target{130.2, 95.6, 16}}, 9));
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.reacquired);
  EXPECT_NEAR(r.x_px, 130.2, 0.5);
  EXPECT_NEAR(r.y_px, 95.6, 0.5);
  r = tracker.Track(Frame(kCols, kRows, {Target{128.9, 96.0, 16}}, 10));
  ASSERT_TRUE(r.found);
  EXPECT_FALSE(r.reacquired);
  EXPECT_NEAR(r.x_px, 128.9, 0.5);
}

// Two targets far apart: A is degraded by blur, B is clean.
cv::Mat TwoTargets(double ax, double bx, bool blur_a, bool blur_b, uint64_t seed) {
  using testing::AddNoise;
  using testing::PasteTargets;
  using testing::TexturedBackground;
  const cv::Mat bg = TexturedBackground(kCols, kRows, seed);
  cv::Mat a = PasteTargets(bg, {Target{ax, 60.0, 16}});
  cv::Mat b = PasteTargets(bg, {Target{bx, 60.0, 16}});
  if (blur_a) cv::GaussianBlur(a, a, cv::Size(0, 0), 1.6);
  if (blur_b) cv::GaussianBlur(b, b, cv::Size(0, 0), 1.6);
  // Left half from the A image, right half from the B image.
  cv::Mat out = bg.clone();
  a(cv::Rect(0, 0, kCols / 2, kRows)).copyTo(out(cv::Rect(0, 0, kCols / 2, kRows)));
  b(cv::Rect(kCols / 2, 0, kCols / 2, kRows)).copyTo(out(cv::Rect(kCols / 2, 0, kCols / 2, kRows)));
  return AddNoise(out, 3.0, seed + 1);
}

TEST(TemplateTracker, BestOfSeveralIsChosenThenKept) {
  TemplateTracker tracker = MakeTracker();
  // B (right) is the better match: it is chosen.
  TrackResult r = tracker.Track(TwoTargets(35.0, 120.0, /*blur_a=*/true, /*blur_b=*/false, 21));
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.reacquired);
  EXPECT_NEAR(r.x_px, 120.0, 0.5);
  // Now A gets sharp and B blurred: A is the better match over the frame, but B stays the
  // current target because it is still found in its window.
  for (int t = 0; t < 5; ++t) {
    const cv::Mat frame = TwoTargets(35.0, 119.0 - t, false, true, 40 + t);
    TemplateTracker fresh = MakeTracker();
    const TrackResult best = fresh.Track(frame);
    ASSERT_TRUE(best.found);
    ASSERT_NEAR(best.x_px, 35.0, 0.5) << "A must now be the better match over the frame";
    r = tracker.Track(frame);
    ASSERT_TRUE(r.found);
    EXPECT_FALSE(r.reacquired);
    EXPECT_NEAR(r.x_px, 119.0 - t, 0.6);
  }
  // Mirror case: A chosen first when it is the better one.
  tracker.Reset();
  r = tracker.Track(TwoTargets(35.0, 120.0, false, true, 60));
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.x_px, 35.0, 0.5);
  r = tracker.Track(TwoTargets(36.0, 120.0, true, false, 61));
  ASSERT_TRUE(r.found);
  EXPECT_FALSE(r.reacquired);
  EXPECT_NEAR(r.x_px, 36.0, 0.6);
}

TEST(TemplateTracker, NoTargetIsNotFound) {
  TemplateTracker tracker = MakeTracker();
  for (uint64_t seed = 200; seed < 205; ++seed) {
    const TrackResult r = tracker.Track(Frame(kCols, kRows, {}, seed));
    EXPECT_FALSE(r.found);
    EXPECT_FALSE(r.reacquired);
    EXPECT_LT(r.score, TrackerConfig{}.acquire_score);
  }
  // Uniform images (black, mid grey, saturated) give no match either.
  for (int v : {0, 128, 255}) {
    const TrackResult r = tracker.Track(cv::Mat(kRows, kCols, CV_8UC1, cv::Scalar(v)));
    EXPECT_FALSE(r.found) << v;
  }
  // An empty image is not an error.
  EXPECT_FALSE(tracker.Track(cv::Mat()).found);
}

TEST(TemplateTracker, TargetDisappearsThenReturns) {
  TemplateTracker tracker = MakeTracker();
  ASSERT_TRUE(tracker.Track(Frame(kCols, kRows, {Target{50.0, 50.0, 16}}, 300)).found);
  EXPECT_FALSE(tracker.Track(Frame(kCols, kRows, {}, 301)).found);
  const TrackResult r = tracker.Track(Frame(kCols, kRows, {Target{52.0, 51.0, 16}}, 302));
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.reacquired);  // forgotten when lost: a full-frame search found it again
  EXPECT_NEAR(r.x_px, 52.0, 0.5);
}

TEST(TemplateTracker, TargetsAtImageBorders) {
  // Template centre at the extreme positions a full template fits: 7.5 .. cols-8.5.
  const double positions[][2] = {{7.5, 7.5},
                                 {kCols - 8.5, 7.5},
                                 {7.5, kRows - 8.5},
                                 {kCols - 8.5, kRows - 8.5},
                                 {8.3, 60.0},
                                 {kCols - 9.2, 60.0}};
  uint64_t seed = 400;
  for (const auto& p : positions) {
    TemplateTracker tracker = MakeTracker();
    TrackResult r = tracker.Track(Frame(kCols, kRows, {Target{p[0], p[1], 16}}, seed++));
    ASSERT_TRUE(r.found) << p[0] << "," << p[1];
    EXPECT_NEAR(r.x_px, p[0], 0.6);
    EXPECT_NEAR(r.y_px, p[1], 0.6);
    // Tracked in a window clamped to the image.
    r = tracker.Track(Frame(kCols, kRows, {Target{p[0], p[1], 16}}, seed++));
    ASSERT_TRUE(r.found);
    EXPECT_FALSE(r.reacquired);
    EXPECT_NEAR(r.x_px, p[0], 0.6);
    EXPECT_NEAR(r.y_px, p[1], 0.6);
  }
}

TEST(TemplateTracker, MovesIntoCornerWithinWindow) {
  TemplateTracker tracker = MakeTracker();
  double x = 30.0;
  double y = 30.0;
  for (int t = 0; t < 12; ++t) {
    const TrackResult r = tracker.Track(Frame(kCols, kRows, {Target{x, y, 16}}, 500 + t));
    ASSERT_TRUE(r.found) << t;
    EXPECT_EQ(r.reacquired, t == 0);
    EXPECT_NEAR(r.x_px, x, 0.6);
    EXPECT_NEAR(r.y_px, y, 0.6);
    x = std::max(7.5, x - 2.5);
    y = std::max(7.5, y - 2.5);
  }
}

TEST(TemplateTracker, ImagesSmallerThanWindowOrTemplate) {
  // 30x24 image: smaller than the 48 px window but larger than the template.
  TemplateTracker tracker = MakeTracker();
  const cv::Mat small = Frame(30, 24, {Target{14.2, 11.7, 16}}, 600);
  TrackResult r = tracker.Track(small);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.x_px, 14.2, 0.6);
  EXPECT_NEAR(r.y_px, 11.7, 0.6);
  r = tracker.Track(Frame(30, 24, {Target{15.0, 11.0, 16}}, 601));
  ASSERT_TRUE(r.found);
  EXPECT_FALSE(r.reacquired);
  EXPECT_NEAR(r.x_px, 15.0, 0.6);
  // Smaller than the template: nothing can match, and nothing throws.
  EXPECT_FALSE(tracker.Track(cv::Mat(10, 40, CV_8UC1, cv::Scalar(128))).found);
  EXPECT_FALSE(tracker.Track(cv::Mat(40, 10, CV_8UC1, cv::Scalar(128))).found);
}

TEST(TemplateTracker, WindowSmallerThanTemplateStillTracks) {
  TrackerConfig config;
  config.search_window = 4;  // enlarged to the template internally
  TemplateTracker tracker = MakeTracker(config);
  ASSERT_TRUE(tracker.Track(Frame(kCols, kRows, {Target{60.0, 60.0, 16}}, 700)).found);
  const TrackResult r = tracker.Track(Frame(kCols, kRows, {Target{60.3, 60.0, 16}}, 701));
  ASSERT_TRUE(r.found);
  EXPECT_FALSE(r.reacquired);
  EXPECT_NEAR(r.x_px, 60.3, 0.6);
}

TEST(TemplateTracker, ColourInputIsConverted) {
  TemplateTracker tracker = MakeTracker();
  cv::Mat bgr;
  cv::cvtColor(Frame(kCols, kRows, {Target{70.4, 40.6, 16}}, 800), bgr, cv::COLOR_GRAY2BGR);
  const TrackResult r = tracker.Track(bgr);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.x_px, 70.4, 0.5);
}

}  // namespace
}  // namespace pursuit::perception
