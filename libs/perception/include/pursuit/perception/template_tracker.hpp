#pragma once
// Grey-scale template tracking by normalised correlation (seed 000 §IV): search a small window
// around the current target's last location; when the best score there falls below
// `lost_score`, re-acquire by searching the whole frame and take the best match above
// `acquire_score` as the new current target (with several visible, the best one wins).

#include <opencv2/core.hpp>

namespace pursuit::perception {

struct TrackerConfig {
  int search_window = 48;      // side of the square search window around the last location, px
  double lost_score = 0.55;    // TM_CCOEFF_NORMED below this in the window: target lost
  double acquire_score = 0.65; // full-frame best must reach this to become the current target
};

struct TrackResult {
  bool found = false;
  double x_px = 0.0;  // template centre in image coordinates (sub-pixel)
  double y_px = 0.0;
  double score = 0.0;
  bool reacquired = false;  // this frame's location came from a full-frame search
};

class TemplateTracker {
 public:
  TemplateTracker(cv::Mat templ, TrackerConfig config);
  void Reset();  // forget the current target: the next frame searches the whole image
  TrackResult Track(const cv::Mat& grey);

 private:
  cv::Mat templ_;
  TrackerConfig config_;
  bool have_target_ = false;
  double last_x_ = 0.0;
  double last_y_ = 0.0;
};

}  // namespace pursuit::perception
