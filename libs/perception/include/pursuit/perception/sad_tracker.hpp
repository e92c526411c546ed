#pragma once
// Area-correlation tracking by sum of absolute differences (seed 001 §5, the Fujitsu card's
// 8x8 SAD correlations): a template captured from one frame is searched for in a window around
// its last location in the next. Tracking fails when the best match is too poor (the target left
// the view or was occluded). The template follows the target's slow change of appearance (it grows
// as the robot approaches) by blending in each good match.

#include <opencv2/core.hpp>

namespace pursuit::perception {

struct SadTrackerConfig {
  int template_px = 8;          // side of the square template
  int search_radius_px = 8;     // the window: last location +- this, in x and y
  double lost_mean_diff = 28.0; // best match's mean absolute difference per value above this: lost
  double template_blend = 0.3;  // weight of a good match blended into the template each frame
};

struct SadMatch {
  bool found = false;
  double x_px = 0.0;          // template centre (pixel-index coordinates, like TemplateTracker)
  double y_px = 0.0;
  double mean_diff = 0.0;     // SAD / (template values); 0 is a perfect match
};

// Sum of absolute differences between `templ` and the equally sized patch of `image` whose top-left
// corner is (x, y); both CV_8UC1 or both CV_8UC3. The patch must lie inside the image.
double SumOfAbsoluteDifferences(const cv::Mat& image, const cv::Mat& templ, int x, int y);

class SadTracker {
 public:
  explicit SadTracker(SadTrackerConfig config);
  // Captures the template centred on (x_px, y_px), clamped inside the image.
  void Start(const cv::Mat& image, double x_px, double y_px);
  void Reset();
  bool Active() const { return active_; }
  // Searches the window around the last location; a poor best match ends tracking (found false).
  SadMatch Track(const cv::Mat& image);
  // SAD correlations evaluated by the last Track (the window's size), for cost accounting.
  int LastCorrelations() const { return last_correlations_; }
  const SadTrackerConfig& Config() const { return config_; }

 private:
  SadTrackerConfig config_;
  cv::Mat templ_;   // CV_8U, the image's channels
  cv::Mat blended_; // CV_32F copy that good matches are blended into
  bool active_ = false;
  int x_ = 0;  // top-left corner of the last match
  int y_ = 0;
  int last_correlations_ = 0;
};

}  // namespace pursuit::perception
