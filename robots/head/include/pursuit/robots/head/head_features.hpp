#pragma once
// The head's visual state (seed 000 Fig. 4): pixel error x of the current target to the desired
// position, and its pixel velocity dx estimated from two consecutive frames.

#include <opencv2/core.hpp>

#include "pursuit/perception/template_tracker.hpp"

namespace pursuit::perception {

struct HeadFeatureConfig {
  TrackerConfig tracker;
  int template_px = 16;             // bullseye template size
  double desired_x_offset_px = 0.0; // desired target position relative to the image centre
  double frame_rate_hz = 15.0;      // to express dx in pixels per second
};

struct HeadFeatures {
  bool visible = false;
  double x_px = 0.0;     // target x minus desired x (+ is right); 0 when not visible
  double dx_pxps = 0.0;  // (x_t - x_{t-1}) * frame rate; 0 on the first frame after (re)acquiring
  double score = 0.0;    // correlation of the match
};

class HeadFeatureExtractor {
 public:
  explicit HeadFeatureExtractor(HeadFeatureConfig config);
  void Reset();  // new episode
  HeadFeatures Process(const cv::Mat& grey);

 private:
  HeadFeatureConfig config_;
  TemplateTracker tracker_;
  bool have_previous_ = false;
  double previous_x_ = 0.0;
};

}  // namespace pursuit::perception
