#include "pursuit/robots/head/head_features.hpp"

#include <utility>

#include "pursuit/perception/bullseye.hpp"

namespace pursuit::perception {

HeadFeatureExtractor::HeadFeatureExtractor(HeadFeatureConfig config)
    : config_(std::move(config)),
      tracker_(MakeBullseyeTemplate(config_.template_px), config_.tracker) {}

void HeadFeatureExtractor::Reset() {
  tracker_.Reset();
  have_previous_ = false;
  previous_x_ = 0.0;
}

HeadFeatures HeadFeatureExtractor::Process(const cv::Mat& grey) {
  HeadFeatures features;
  const TrackResult track = tracker_.Track(grey);
  if (!track.found) {
    have_previous_ = false;
    return features;
  }
  // Centre convention: pixel-index coordinates (pixel j's centre is at j), so the image centre
  // is (cols - 1) / 2 -- the same convention as TemplateTracker's template centre. A target
  // drawn centred in an even-width image therefore has x = 0.
  const double desired_x = (grey.cols - 1) / 2.0 + config_.desired_x_offset_px;
  features.visible = true;
  features.x_px = track.x_px - desired_x;
  features.score = track.score;
  // A velocity needs two consecutive frames of the same target: not on the first frame after
  // the target was (re)acquired, which may be a different target.
  if (have_previous_ && !track.reacquired) {
    features.dx_pxps = (features.x_px - previous_x_) * config_.frame_rate_hz;
  }
  have_previous_ = true;
  previous_x_ = features.x_px;
  return features;
}

}  // namespace pursuit::perception
