#include "bullseye_render.hpp"

#include <algorithm>
#include <cmath>

namespace pursuit::sim {

namespace {
constexpr int kSamples = 4;  // per pixel side
}  // namespace

void DrawBullseye(cv::Mat& image, double x, double y, double radius_px) {
  CV_Assert(image.type() == CV_8UC1);
  if (radius_px <= 0.0) return;
  const int j0 = std::max(0, static_cast<int>(std::floor(x - radius_px)));
  const int j1 = std::min(image.cols, static_cast<int>(std::ceil(x + radius_px)) + 1);
  const int i0 = std::max(0, static_cast<int>(std::floor(y - radius_px)));
  const int i1 = std::min(image.rows, static_cast<int>(std::ceil(y + radius_px)) + 1);
  const double r2_outer = radius_px * radius_px;
  const double r2_ring_out = r2_outer * kBullseyeRingOuter * kBullseyeRingOuter;
  const double r2_ring_in = r2_outer * kBullseyeRingInner * kBullseyeRingInner;
  constexpr double kWeight = 1.0 / (kSamples * kSamples);
  for (int i = i0; i < i1; ++i) {
    auto* row = image.ptr<uint8_t>(i);
    for (int j = j0; j < j1; ++j) {
      double covered = 0.0;
      double sum = 0.0;
      for (int si = 0; si < kSamples; ++si) {
        const double dy = i + (si + 0.5) / kSamples - y;
        for (int sj = 0; sj < kSamples; ++sj) {
          const double dx = j + (sj + 0.5) / kSamples - x;
          const double r2 = dx * dx + dy * dy;
          if (r2 >= r2_outer) continue;
          covered += kWeight;
          sum += kWeight * ((r2 >= r2_ring_in && r2 < r2_ring_out) ? kBullseyeBright : kBullseyeDark);
        }
      }
      if (covered == 0.0) continue;
      row[j] = cv::saturate_cast<uint8_t>(sum + (1.0 - covered) * row[j]);
    }
  }
}

}  // namespace pursuit::sim
