#pragma once
// Hand-coded baseline of seed 002's snake, "gait-steer": the slithering gait (run inside the env,
// SnakeControlMode::kIndirect) steered proportionally to the head-to-target bearing.
//
// Observation (kSnakeObservationSize = 49 values, perception::SnakeObservation): the one-hot red
// pixels of image row 15 (image_width values, column 0 = left), 8 joint angles (rad), the 8
// commanded joint targets of the last physics step (rad), head speed (m/s).
// Action (1 value): the gait bias b in [-max_bias, max_bias]. The env turns b into a per-joint
// offset (pursuit::sim::SlitheringGaitConfig, "bias reading"):
//   offset(b) = m / b                for |b| >= r_min    (m = module_length_m, r_min =
//   offset(b) = m * b / r_min^2      for |b| <  r_min     bias_min_radius_m)
// so the offset m * kappa bends the body on a circle of curvature kappa: b is roughly the turning
// radius (b > 0 turns left).
//
// The law. Bearing beta (rad, + = target left of the optical axis) from the centroid of the red
// pixels through the pinhole model of the camera. Desired curvature kappa = steer_gain * beta,
// saturated at |kappa| <= 1 / r_min (the sharpest turn the env offers). The action is the b whose
// offset is m * kappa:
//   |kappa| >= 1 / max_bias:  b = 1 / kappa           (the radius branch, |b| in [r_min, max_bias])
//   |kappa| <  1 / max_bias:  b = kappa * r_min^2     (the branch near 0, |b| < r_min^2/max_bias)
// The per-joint offset the env applies is then exactly m * kappa: continuous and proportional to
// the bearing up to the saturation, 0 (straight) for a target dead ahead. (b itself jumps from
// r_min^2 / max_bias to max_bias at |kappa| = 1 / max_bias, where both mean the same offset m /
// max_bias; the simpler "b = 0 below 1 / max_bias" would put a dead band on small bearings.)
//
// Target not visible (no red pixel in the row). Act is batched over independent envs and must be
// stateless, but the observation remembers the last command: the commanded targets of joints
// 1..K-1 are offset(b_prev) (ramped in by the gait's smoothing) plus the gait's wave, whose mean
// over those joints is small (at most 0.12 rad with Table 3.1's gait, against 0.7 rad for the
// sharpest turn, so the side is reliable once the last |b| was below about 3). With
// search_when_lost (the default) the controller turns at the sharpest radius (|b| = r_min) towards
// the side of that mean (left when it is >= 0), i.e. it keeps turning the way it was turning when
// the target left the image; otherwise it goes straight (b = 0). Success with and without the
// search: docs/results/snake-ppo.md, "gait-steer baseline".

#include "pursuit/learn/policy.hpp"

namespace pursuit::learn {

inline constexpr int kSnakeObservationSize = 49;  // 32 one-hot red pixels of image row 15,
                                                  // 8 joint angles, 8 commanded joint targets,
                                                  // head speed

struct SnakeControllerConfig {
  int image_width = 32;    // one-hot values at the start of the observation
  double hfov_deg = 90.0;  // camera horizontal field of view
  // Desired path curvature per radian of bearing, 1/(m rad). Tuned with
  // tests/bench/snake_baseline_bench on both tracks: 0.25 is in the middle of the plateau of gains
  // that succeed (figures: docs/results/snake-ppo.md, "gait-steer baseline").
  double steer_gain = 0.25;
  double module_length_m = 0.35;
  double bias_min_radius_m = 0.5;
  double max_bias = 10.0;  // action range of b: [-max_bias, max_bias]
  // Target lost: turn at the sharpest radius towards the side the last command turned to (read
  // from the commanded joint targets), instead of going straight.
  bool search_when_lost = true;
};

// Bearing (rad, positive = target to the LEFT of the optical axis) of the centroid of the
// non-zero entries of `one_hot` (`width` pixels, column 0 = left) through a pinhole camera of
// horizontal field of view `hfov_deg`. Sets *visible (if not null) to whether any pixel is set;
// returns 0 when none is.
double SnakeBearingFromRow(const float* one_hot, int width, double hfov_deg, bool* visible);

// The bias b for a desired path curvature `curvature` (1/m, + = left), saturated at
// 1 / bias_min_radius_m, as described above.
double SnakeBiasForCurvature(double curvature, const SnakeControllerConfig& config);

class GaitSteerController final : public Policy {
 public:
  // Throws core::ConfigError (a core::UsageError) listing every problem: a non-positive width,
  // module length, radius or max_bias, a field of view outside (0, 180) degrees, a negative
  // gain, or bias_min_radius_m > max_bias.
  explicit GaitSteerController(SnakeControllerConfig config = {});
  std::string Name() const override { return "gait-steer"; }
  int ObservationSize() const override { return config_.image_width + 17; }
  int ActionSize() const override { return 1; }
  // Throws std::invalid_argument when observations do not have ObservationSize() columns.
  Matrix Act(const Matrix& observations) override;
  const SnakeControllerConfig& Config() const { return config_; }

 private:
  SnakeControllerConfig config_;
};

}  // namespace pursuit::learn
