#pragma once
// Perception for the mobile robot (seed 001 §2, §5): the carpet grid and its processing, target
// detection on the raw grid, and SAD tracking of a detected target until the match is too poor,
// the matched patch is carpet again or is no longer surrounded by carpet (then wandering resumes). Produces mobile_observation.hpp's
// vector from a colour frame and the robot's 4 proprioception values (t, r, ts, rs, normalised).

#include <opencv2/core.hpp>

#include <span>
#include <string>
#include <vector>

#include "pursuit/perception/sad_tracker.hpp"
#include "pursuit/robots/mobile/carpet_grid.hpp"

namespace pursuit::perception {

struct MobileFeatureConfig {
  CarpetGridConfig grid;
  SadTrackerConfig tracker;
  double goal_col_frac = 0.5;  // goal position, as a fraction of the width from the left
  double goal_row_frac = 0.7;  // ... and of the height from the top
  // A pixel differing from the carpet template's mean colour by more than this (sum over B, G, R)
  // belongs to an object: a detected cell needs one to be acquired, a tracked patch to be kept.
  // The corridor lighting alone shifts the carpet by up to about 80; the objects differ by 270.
  double object_contrast = 120.0;
  // A target is acquired, and kept, while the ring this far outside its patch is at least this
  // fraction carpet ("surrounded by carpet"; a pillar's or a wall's edge is about half).
  int surround_px = 6;
  double surround_carpet_frac = 0.75;
};

struct MobileFeatures {
  std::vector<float> values;  // kMobileObservationSize
  bool tracking = false;
  double target_u = 0, target_v = 0;  // tracked pixel position (when tracking)
  CarpetGridProcessor::Result grid;
  int correlations = 0;  // SAD correlations this frame (grid + tracking)
};

class MobileFeatureExtractor {
 public:
  explicit MobileFeatureExtractor(MobileFeatureConfig config);
  void Reset();
  // `proprioception` = t, r, ts, rs (normalised). Throws std::invalid_argument for a frame that
  // is not CV_8UC3 or proprioception of another size.
  MobileFeatures Process(const cv::Mat& bgr, std::span<const double> proprioception);
  const MobileFeatureConfig& Config() const { return config_; }

 private:
  bool StillAnObject(const cv::Mat& bgr, double u, double v) const;
  MobileFeatureConfig config_;
  CarpetGridProcessor grid_;
  SadTracker tracker_;
  bool have_previous_ = false;
  double previous_x_ = 0, previous_y_ = 0;
};

}  // namespace pursuit::perception
