// Target tracks as data (snake_config.hpp): determinism per seed, the training track of seed 002
// §5.1 (8 m straight, random monotonic periods of [30, 210] steps, eq. 5.1's lead rule) and the
// evaluation track of §5.2 (8 m straight, 90 deg right turn, clockwise circle of radius 40 m).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "pursuit/robots/snake/snake_track.hpp"

namespace pursuit::sim {
namespace {

TEST(SnakeTrack, DeterministicPerSeed) {
  const auto a = GenerateTrack(TrainingTrack(), 42, 1024);
  const auto b = GenerateTrack(TrainingTrack(), 42, 1024);
  const auto c = GenerateTrack(TrainingTrack(), 43, 1024);
  ASSERT_EQ(a.size(), 1025U);
  bool differs = false;
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].x, b[k].x);
    EXPECT_EQ(a[k].y, b[k].y);
    differs = differs || a[k].y != c[k].y;
  }
  EXPECT_TRUE(differs);
}

TEST(SnakeTrack, TrainingTrackStartsStraightThenRandomPeriods) {
  int shortest = 1 << 30;
  int longest = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const auto p = GenerateTrack(TrainingTrack(), seed, 1024);
    EXPECT_EQ(p[0].x, 6.0);
    EXPECT_EQ(p[0].y, 0.0);
    for (int k = 1; k <= 100; ++k) {  // 8 m at 0.08 m/step
      EXPECT_NEAR(p[k].x, 6.0 + 0.08 * k, 1e-9);
      EXPECT_EQ(p[k].y, 0.0);
    }
    int run = 0;
    double sign = 0.0;
    std::vector<int> runs;
    for (size_t k = 101; k < p.size(); ++k) {
      EXPECT_NEAR(p[k].x - p[k - 1].x, 0.08, 1e-9);
      const double dy = p[k].y - p[k - 1].y;
      EXPECT_NEAR(std::abs(dy), 0.05, 1e-9);
      const double s = dy > 0 ? 1.0 : -1.0;
      if (s == sign) {
        ++run;
      } else {
        if (run > 0) runs.push_back(run);
        sign = s;
        run = 1;
      }
    }
    ASSERT_GE(runs.size(), 3U);  // the last, cut by the episode's end, is not checked
    for (int r : runs) {
      EXPECT_GE(r, 30);
      EXPECT_LE(r, 210);
      shortest = std::min(shortest, r);
      longest = std::max(longest, r);
    }
  }
  EXPECT_LT(shortest, 60);  // the lengths spread over the range
  EXPECT_GT(longest, 180);
}

TEST(SnakeTrack, LeadRuleOfEquation51) {
  TargetTrack track(TrainingTrack(), 1);
  track.Advance(TrackPoint{0.0, 0.0});  // head 6 m behind: pace only
  EXPECT_NEAR(track.Position().x, 6.08, 1e-12);
  track.Advance(TrackPoint{3.0, 0.5});  // x = max(6.08 + 0.08, 3 + 4)
  EXPECT_NEAR(track.Position().x, 7.0, 1e-12);
  EXPECT_EQ(track.Position().y, 0.0);
}

TEST(SnakeTrack, EvaluationTrackTurnsRightThenCirclesClockwise) {
  const TrackConfig config = EvaluationTrack();
  TargetTrack track(config, 7);
  for (int k = 1; k <= 100; ++k) {
    track.Advance();
    EXPECT_NEAR(track.Position().x, 6.0 + 0.08 * k, 1e-9);
    EXPECT_NEAR(track.Position().y, 0.0, 1e-9);
  }
  // Past the turn point (14, 0): heading -90 deg, on the circle whose centre is 40 m behind the
  // turn point on the x axis.
  track.Advance();
  EXPECT_NEAR(track.HeadingRad(), -std::numbers::pi / 2, 0.0021);  // at most one step of arc
  const double cx = 14.0 - 40.0;
  double previous_angle = std::atan2(track.Position().y, track.Position().x - cx);
  EXPECT_NEAR(std::hypot(track.Position().x - cx, track.Position().y), 40.0, 1e-9);
  int steps = 101;
  bool finished = false;
  while (!finished && steps < 2000) {
    EXPECT_FALSE(track.Finished());
    track.Advance();
    ++steps;
    const TrackPoint p = track.Position();
    EXPECT_NEAR(std::hypot(p.x - cx, p.y), 40.0, 1e-9);
    const double angle = std::atan2(p.y, p.x - cx);
    EXPECT_LT(angle, previous_angle);  // clockwise
    EXPECT_NEAR(previous_angle - angle, 0.08 / 40.0, 1e-9);
    previous_angle = angle;
    finished = track.Finished();
  }
  ASSERT_TRUE(finished);
  EXPECT_LT(track.Position().x, 6.0 - 14.0);
  // 8 m + the arc to x = -8 (acos(18/40) of 40 m) at 0.08 m/step.
  EXPECT_NEAR(steps, 100 + 40.0 * std::acos(18.0 / 40.0) / 0.08, 1.0);
}

TEST(SnakeTrack, NewTrackNeedsNoCode) {
  TrackConfig config;
  config.start_x_m = 0.0;
  config.pace_m_per_step = 0.1;
  TrackSegment turn;
  turn.kind = TrackSegment::kTurn;
  turn.angle_deg = 90.0;  // left, on an arc of radius 5 m
  turn.radius_m = 5.0;
  TrackSegment straight;
  straight.kind = TrackSegment::kStraight;
  straight.length_m = 1.0;
  config.segments = {turn, straight};
  TargetTrack track(config, 0);
  const int arc_steps = static_cast<int>(std::lround(5.0 * std::numbers::pi / 2 / 0.1));
  for (int k = 0; k < arc_steps + 10; ++k) track.Advance();
  // Arc ends at (5, 5) heading +y, then 1 m more (rounding of the arc to whole steps included).
  const double walked = 0.1 * (arc_steps + 10) - 5.0 * std::numbers::pi / 2;
  EXPECT_NEAR(track.Position().x, 5.0, 1e-9);
  EXPECT_NEAR(track.Position().y, 5.0 + walked, 1e-9);
  EXPECT_NEAR(track.HeadingRad(), std::numbers::pi / 2, 1e-9);
  EXPECT_EQ(track.SegmentIndex(), 2);  // past the last: straight on
}

}  // namespace
}  // namespace pursuit::sim
