// SAD tracking: follows a patch that moves within the window, fails when the best match is too
// poor (the patch is gone), and blends its template towards a slowly changing target.
#include "pursuit/perception/sad_tracker.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace pursuit::perception {
namespace {

cv::Mat Scene(int x, int y, bool with_target = true) {
  cv::Mat image(80, 112, CV_8UC3, cv::Scalar(150, 120, 110));
  if (with_target) cv::circle(image, {x, y}, 3, cv::Scalar(30, 140, 240), cv::FILLED);
  return image;
}

TEST(SadTracker, SumOfAbsoluteDifferencesCountsEveryChannel) {
  cv::Mat a(2, 2, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::Mat b(2, 2, CV_8UC3, cv::Scalar(11, 18, 30));
  EXPECT_DOUBLE_EQ(SumOfAbsoluteDifferences(a, b, 0, 0), 4 * 3.0);
}

TEST(SadTracker, FollowsATargetMovingWithinItsWindow) {
  SadTracker tracker({});
  tracker.Start(Scene(50, 40), 50, 40);
  int x = 50, y = 40;
  for (int i = 0; i < 10; ++i) {
    x += 3;
    y -= 2;
    const SadMatch m = tracker.Track(Scene(x, y));
    ASSERT_TRUE(m.found) << "frame " << i;
    EXPECT_NEAR(m.x_px, x, 1.0);
    EXPECT_NEAR(m.y_px, y, 1.0);
  }
  EXPECT_EQ(tracker.LastCorrelations(), 17 * 17);  // +-8 px in x and y
}

TEST(SadTracker, FailsWhenTheTargetIsGoneOrJumpsOutOfTheWindow) {
  SadTrackerConfig config;
  config.lost_mean_diff = 10.0;
  SadTracker tracker(config);
  tracker.Start(Scene(50, 40), 50, 40);
  EXPECT_TRUE(tracker.Track(Scene(52, 40)).found);
  EXPECT_FALSE(tracker.Track(Scene(90, 40)).found);  // 38 px away, beyond the +-8 px window
  EXPECT_FALSE(tracker.Active());
  EXPECT_FALSE(tracker.Track(Scene(90, 40)).found);  // stays lost until started again
  tracker.Start(Scene(50, 40), 50, 40);
  EXPECT_FALSE(tracker.Track(Scene(0, 0, false)).found);
}

}  // namespace
}  // namespace pursuit::perception
