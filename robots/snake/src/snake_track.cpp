#include "pursuit/robots/snake/snake_track.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "pursuit/robots/snake/snake_config.hpp"

namespace pursuit::sim {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Path length of a segment (kTurn with radius 0 has none; unbounded ones are infinite).
double SegmentLength(const TrackSegment& s) {
  switch (s.kind) {
    case TrackSegment::kStraight:
      return s.length_m;
    case TrackSegment::kTurn:
      return s.radius_m * std::abs(s.angle_deg) * kSnakeDegToRad;
    case TrackSegment::kCircle:
      return s.angle_deg == 0.0 ? kInfinity : s.radius_m * std::abs(s.angle_deg) * kSnakeDegToRad;
    case TrackSegment::kRandomPeriods:
      return s.length_m <= 0.0 ? kInfinity : s.length_m;
  }
  return 0.0;
}

// +1 for a left (CCW) arc, -1 for a right one.
double ArcSign(const TrackSegment& s) {
  if (s.kind == TrackSegment::kCircle) return s.clockwise ? -1.0 : 1.0;
  return s.angle_deg >= 0.0 ? 1.0 : -1.0;
}
}  // namespace

TargetTrack::TargetTrack(TrackConfig config, uint64_t seed)
    : config_(std::move(config)),
      rng_(seed),
      position_{config_.start_x_m, config_.start_y_m},
      heading_(config_.start_heading_deg * kSnakeDegToRad) {
  EnterSegment();
}

bool TargetTrack::Finished() const {
  return config_.finish_below_x_m.has_value() && position_.x < *config_.finish_below_x_m;
}

// Sets up the segment at segment_ and skips those that take no path length (sharp corners,
// empty straights), applying their heading change.
void TargetTrack::EnterSegment() {
  progress_ = 0.0;
  while (segment_ < static_cast<int>(config_.segments.size())) {
    const TrackSegment& s = config_.segments[segment_];
    if (s.kind == TrackSegment::kTurn && s.radius_m <= 0.0) {
      heading_ += s.angle_deg * kSnakeDegToRad;
      ++segment_;
      continue;
    }
    if (SegmentLength(s) <= 0.0) {
      ++segment_;
      continue;
    }
    if (s.kind == TrackSegment::kRandomPeriods) {
      lateral_sign_ = (rng_() & 1U) != 0U ? 1.0 : -1.0;
      std::uniform_int_distribution<int> period(s.period_min_steps, s.period_max_steps);
      period_steps_left_ = period(rng_);
    }
    return;
  }
}

void TargetTrack::Walk(double distance) {
  while (distance > 0.0) {
    if (segment_ >= static_cast<int>(config_.segments.size())) {
      position_.x += distance * std::cos(heading_);
      position_.y += distance * std::sin(heading_);
      return;
    }
    const TrackSegment& s = config_.segments[segment_];
    const double take = std::min(distance, SegmentLength(s) - progress_);
    if (s.kind == TrackSegment::kStraight || s.kind == TrackSegment::kRandomPeriods) {
      position_.x += take * std::cos(heading_);
      position_.y += take * std::sin(heading_);
    } else {
      // Arc about the centre radius_m to the left (sign +1) or right (-1) of the heading.
      const double sign = ArcSign(s);
      const double cx = position_.x - sign * s.radius_m * std::sin(heading_);
      const double cy = position_.y + sign * s.radius_m * std::cos(heading_);
      heading_ += sign * take / s.radius_m;
      position_.x = cx + sign * s.radius_m * std::sin(heading_);
      position_.y = cy - sign * s.radius_m * std::cos(heading_);
    }
    progress_ += take;
    distance -= take;
    if (progress_ >= SegmentLength(s)) {
      ++segment_;
      EnterSegment();
    }
  }
}

void TargetTrack::Advance(std::optional<TrackPoint> head) {
  // Sideways motion of a random-periods segment: once per step, across the heading.
  if (segment_ < static_cast<int>(config_.segments.size())) {
    const TrackSegment& s = config_.segments[segment_];
    if (s.kind == TrackSegment::kRandomPeriods) {
      position_.x += -lateral_sign_ * s.lateral_m_per_step * std::sin(heading_);
      position_.y += lateral_sign_ * s.lateral_m_per_step * std::cos(heading_);
      if (--period_steps_left_ <= 0) {
        lateral_sign_ = -lateral_sign_;
        std::uniform_int_distribution<int> period(s.period_min_steps, s.period_max_steps);
        period_steps_left_ = period(rng_);
      }
    }
  }
  double distance = config_.pace_m_per_step;
  if (head && config_.lead_m > 0.0) {
    // Eq. 5.1: x_{i+1} = max(x_i + pace, s_x + lead), measured along the current heading.
    const double ahead = (head->x - position_.x) * std::cos(heading_) +
                         (head->y - position_.y) * std::sin(heading_) + config_.lead_m;
    distance = std::max(distance, ahead);
  }
  Walk(distance);
}

std::vector<TrackPoint> GenerateTrack(const TrackConfig& config, uint64_t seed, int steps) {
  TargetTrack track(config, seed);
  std::vector<TrackPoint> points;
  points.reserve(static_cast<size_t>(std::max(steps, 0)) + 1);
  points.push_back(track.Position());
  for (int k = 0; k < steps; ++k) {
    track.Advance();
    points.push_back(track.Position());
  }
  return points;
}

}  // namespace pursuit::sim
