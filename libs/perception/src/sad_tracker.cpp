#include "pursuit/perception/sad_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace pursuit::perception {

double SumOfAbsoluteDifferences(const cv::Mat& image, const cv::Mat& templ, int x, int y) {
  const int values_per_row = templ.cols * templ.channels();
  long sum = 0;
  for (int r = 0; r < templ.rows; ++r) {
    const uchar* a = image.ptr<uchar>(y + r) + static_cast<ptrdiff_t>(x) * image.channels();
    const uchar* b = templ.ptr<uchar>(r);
    for (int i = 0; i < values_per_row; ++i) sum += std::abs(int(a[i]) - int(b[i]));
  }
  return static_cast<double>(sum);
}

SadTracker::SadTracker(SadTrackerConfig config) : config_(config) {
  if (config_.template_px < 2 || config_.search_radius_px < 0) {
    throw std::invalid_argument("SadTracker: template_px must be >= 2, search_radius_px >= 0");
  }
}

void SadTracker::Start(const cv::Mat& image, double x_px, double y_px) {
  const int side = config_.template_px;
  if (image.cols < side || image.rows < side) {
    throw std::invalid_argument("SadTracker::Start: image smaller than the template");
  }
  // Pixel-index centre convention: a template at top-left x covers x .. x+side-1, centre
  // x + (side-1)/2.
  x_ = std::clamp(static_cast<int>(std::lround(x_px - (side - 1) / 2.0)), 0, image.cols - side);
  y_ = std::clamp(static_cast<int>(std::lround(y_px - (side - 1) / 2.0)), 0, image.rows - side);
  templ_ = image(cv::Rect(x_, y_, side, side)).clone();
  templ_.convertTo(blended_, CV_32F);
  active_ = true;
}

void SadTracker::Reset() {
  active_ = false;
  last_correlations_ = 0;
}

SadMatch SadTracker::Track(const cv::Mat& image) {
  SadMatch match;
  last_correlations_ = 0;
  if (!active_) return match;
  if (image.type() != templ_.type()) {
    throw std::invalid_argument("SadTracker::Track: image type differs from the template's");
  }
  const int side = config_.template_px;
  const int r = config_.search_radius_px;
  const int x0 = std::max(0, x_ - r);
  const int x1 = std::min(image.cols - side, x_ + r);
  const int y0 = std::max(0, y_ - r);
  const int y1 = std::min(image.rows - side, y_ + r);
  double best = std::numeric_limits<double>::infinity();
  int best_x = x_;
  int best_y = y_;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double sad = SumOfAbsoluteDifferences(image, templ_, x, y);
      ++last_correlations_;
      // Ties go to the match nearest the last location (a flat patch matches everywhere).
      if (sad < best || (sad == best && std::abs(x - x_) + std::abs(y - y_) <
                                            std::abs(best_x - x_) + std::abs(best_y - y_))) {
        best = sad;
        best_x = x;
        best_y = y;
      }
    }
  }
  const double values = static_cast<double>(side) * side * templ_.channels();
  match.mean_diff = best / values;
  if (last_correlations_ == 0 || match.mean_diff > config_.lost_mean_diff) {
    active_ = false;
    return match;
  }
  x_ = best_x;
  y_ = best_y;
  match.found = true;
  match.x_px = x_ + (side - 1) / 2.0;
  match.y_px = y_ + (side - 1) / 2.0;
  if (config_.template_blend > 0.0) {
    cv::Mat patch;
    image(cv::Rect(x_, y_, side, side)).convertTo(patch, CV_32F);
    cv::addWeighted(blended_, 1.0 - config_.template_blend, patch, config_.template_blend, 0.0,
                    blended_);
    blended_.convertTo(templ_, templ_.type());
  }
  return match;
}

}  // namespace pursuit::perception
