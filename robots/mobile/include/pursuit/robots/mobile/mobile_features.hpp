#pragma once
// Perception for the mobile robot (seed 001 §2, §5): the carpet grid and its processing, target
// detection on the raw grid, and SAD tracking of a detected target until the match is too poor or
// the matched patch is carpet again (then wandering resumes). Produces mobile_observation.hpp's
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
  // A matched patch whose most different pixel is within this (sum over B, G, R) of the carpet
  // template's mean colour is carpet: the target is gone.
  double object_contrast = 70.0;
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

 private:
  bool StillAnObject(const cv::Mat& bgr, double u, double v) const;
  MobileFeatureConfig config_;
  CarpetGridProcessor grid_;
  SadTracker tracker_;
  bool have_previous_ = false;
  double previous_x_ = 0, previous_y_ = 0;
};

}  // namespace pursuit::perception
