#pragma once
// Target motion along a track (snake_config.hpp, TrackConfig): a list of segments walked at the
// track's pace, with eq. 5.1's lead rule against the robot's head. Deterministic for a seed: the
// only randomness (kRandomPeriods' first sign and period lengths) comes from mt19937_64(seed).

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "pursuit/robots/snake/snake_config.hpp"

namespace pursuit::sim {

struct TrackPoint {
  double x = 0.0;
  double y = 0.0;
};

class TargetTrack {
 public:
  TargetTrack(TrackConfig config, uint64_t seed);

  TrackPoint Position() const { return position_; }
  double HeadingRad() const { return heading_; }
  // Index of the segment being walked; == segments.size() once past the last one.
  int SegmentIndex() const { return segment_; }
  // The target's x fell below finish_below_x_m.
  bool Finished() const;
  // One control step. `head`: the robot head's position for the lead rule (none: pace only).
  void Advance(std::optional<TrackPoint> head = std::nullopt);
  const TrackConfig& Config() const { return config_; }

 private:
  void EnterSegment();
  void Walk(double distance);

  TrackConfig config_;
  std::mt19937_64 rng_;
  TrackPoint position_;
  double heading_ = 0.0;  // rad, CCW from +x
  int segment_ = 0;
  double progress_ = 0.0;      // metres walked in the current segment
  int period_steps_left_ = 0;  // kRandomPeriods
  double lateral_sign_ = 1.0;  // kRandomPeriods
};

// The target's positions for `steps` control steps with no robot nearby (pace only):
// steps + 1 points, the first being the start.
std::vector<TrackPoint> GenerateTrack(const TrackConfig& config, uint64_t seed, int steps);

}  // namespace pursuit::sim
