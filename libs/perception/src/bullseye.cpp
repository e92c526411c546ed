#include "pursuit/perception/bullseye.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pursuit::perception {
namespace {

constexpr int kBackgroundGrey = 128;
constexpr int kDiscGrey = 30;
constexpr int kRingGrey = 225;
constexpr double kRingInner = 0.25;  // fractions of the disc radius R
constexpr double kRingOuter = 0.55;
// Each pixel is the mean of kSupersample x kSupersample point samples of the ideal pattern:
// anti-aliased edges, so the template matches a pattern rendered at any sub-pixel position.
constexpr int kSupersample = 8;

double PatternGrey(double r, double radius) {
  if (r >= radius) return kBackgroundGrey;
  if (r >= kRingOuter * radius) return kDiscGrey;
  if (r >= kRingInner * radius) return kRingGrey;
  return kDiscGrey;
}

}  // namespace

cv::Mat MakeBullseyeTemplate(int size_px) {
  if (size_px < 3) {
    throw std::invalid_argument("MakeBullseyeTemplate: size_px must be >= 3, got " +
                                std::to_string(size_px));
  }
  // Continuous coordinates: pixel (i, j) covers [j, j+1) x [i, i+1); the disc is centred at
  // (size/2, size/2), i.e. pixel-index coordinate (size-1)/2, the template centre convention
  // TemplateTracker reports.
  const double radius = size_px / 2.0;
  const double centre = size_px / 2.0;
  cv::Mat templ(size_px, size_px, CV_8UC1);
  for (int i = 0; i < size_px; ++i) {
    for (int j = 0; j < size_px; ++j) {
      double sum = 0.0;
      for (int si = 0; si < kSupersample; ++si) {
        const double y = i + (si + 0.5) / kSupersample - centre;
        for (int sj = 0; sj < kSupersample; ++sj) {
          const double x = j + (sj + 0.5) / kSupersample - centre;
          sum += PatternGrey(std::hypot(x, y), radius);
        }
      }
      templ.at<uint8_t>(i, j) =
          cv::saturate_cast<uint8_t>(sum / (kSupersample * kSupersample));
    }
  }
  return templ;
}

}  // namespace pursuit::perception
