#include "pursuit/perception/template_tracker.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace pursuit::perception {
namespace {

struct Peak {
  bool valid = false;
  double x = 0.0;  // template centre, image pixel-index coordinates, sub-pixel
  double y = 0.0;
  double score = 0.0;
};

// Offset in [-0.5, 0.5] of the vertex of the parabola through (-1, l), (0, c), (1, r).
double ParabolaOffset(double l, double c, double r) {
  const double denom = l - 2.0 * c + r;
  if (!(denom < 0.0)) return 0.0;  // not a maximum (flat or NaN): no refinement
  return std::clamp(0.5 * (l - r) / denom, -0.5, 0.5);
}

// Best TM_CCOEFF_NORMED match of `templ` inside `roi` of `image`, as a template centre in
// image coordinates, refined to sub-pixel by a parabola through the maximum and its neighbours
// along x and along y (where they exist inside the result map).
Peak MatchIn(const cv::Mat& image, const cv::Rect& roi, const cv::Mat& templ) {
  Peak peak;
  if (roi.width < templ.cols || roi.height < templ.rows) return peak;
  cv::Mat result;
  cv::matchTemplate(image(roi), templ, result, cv::TM_CCOEFF_NORMED);
  // Uniform regions can give non-finite or out-of-range values; they are never a match.
  cv::patchNaNs(result, -1.0);
  double max_val = 0.0;
  cv::Point max_loc;
  cv::minMaxLoc(result, nullptr, &max_val, nullptr, &max_loc);
  if (!std::isfinite(max_val)) return peak;
  const auto at = [&](int r, int c) { return static_cast<double>(result.at<float>(r, c)); };
  double dx = 0.0;
  double dy = 0.0;
  if (max_loc.x > 0 && max_loc.x + 1 < result.cols) {
    dx = ParabolaOffset(at(max_loc.y, max_loc.x - 1), max_val, at(max_loc.y, max_loc.x + 1));
  }
  if (max_loc.y > 0 && max_loc.y + 1 < result.rows) {
    dy = ParabolaOffset(at(max_loc.y - 1, max_loc.x), max_val, at(max_loc.y + 1, max_loc.x));
  }
  peak.valid = true;
  peak.x = roi.x + max_loc.x + dx + (templ.cols - 1) / 2.0;
  peak.y = roi.y + max_loc.y + dy + (templ.rows - 1) / 2.0;
  peak.score = std::min(max_val, 1.0);
  return peak;
}

// Start of a `side`-long interval centred on `centre`, shifted to lie inside [0, extent).
int WindowStart(double centre, int side, int extent) {
  const int start = static_cast<int>(std::lround(centre - (side - 1) / 2.0));
  return std::clamp(start, 0, std::max(0, extent - side));
}

}  // namespace

TemplateTracker::TemplateTracker(cv::Mat templ, TrackerConfig config)
    : templ_(std::move(templ)), config_(config) {
  if (templ_.empty() || templ_.channels() != 1) {
    throw std::invalid_argument("TemplateTracker: template must be a non-empty 1-channel image");
  }
  if (templ_.depth() != CV_8U) templ_.convertTo(templ_, CV_8U);
}

void TemplateTracker::Reset() {
  have_target_ = false;
  last_x_ = 0.0;
  last_y_ = 0.0;
}

TrackResult TemplateTracker::Track(const cv::Mat& grey) {
  TrackResult out;
  if (grey.empty()) {
    Reset();
    return out;
  }
  cv::Mat image = grey;
  if (image.channels() == 3) {
    cv::cvtColor(grey, image, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(grey, image, cv::COLOR_BGRA2GRAY);
  } else if (image.channels() != 1) {
    throw std::invalid_argument("TemplateTracker::Track: expected a 1-, 3- or 4-channel image");
  }
  if (image.depth() != CV_8U) image.convertTo(image, CV_8U);

  if (have_target_) {
    // The window is never smaller than the template, and shrinks to the image when the image
    // is smaller than the window; near borders it is shifted inwards, not cropped.
    const int side = std::max({config_.search_window, templ_.cols, templ_.rows});
    const int w = std::min(side, image.cols);
    const int h = std::min(side, image.rows);
    const cv::Rect roi(WindowStart(last_x_, w, image.cols), WindowStart(last_y_, h, image.rows),
                       w, h);
    const Peak peak = MatchIn(image, roi, templ_);
    if (peak.valid && peak.score >= config_.lost_score) {
      last_x_ = peak.x;
      last_y_ = peak.y;
      out.found = true;
      out.x_px = peak.x;
      out.y_px = peak.y;
      out.score = peak.score;
      return out;
    }
  }
  // No current target, or it was lost: the best match over the whole frame.
  const Peak peak = MatchIn(image, cv::Rect(0, 0, image.cols, image.rows), templ_);
  if (peak.valid && peak.score >= config_.acquire_score) {
    have_target_ = true;
    last_x_ = peak.x;
    last_y_ = peak.y;
    out.found = true;
    out.reacquired = true;
    out.x_px = peak.x;
    out.y_px = peak.y;
    out.score = peak.score;
    return out;
  }
  Reset();
  out.score = peak.valid ? peak.score : 0.0;
  return out;
}

}  // namespace pursuit::perception
