#pragma once
// Synthetic camera frames for perception tests: a random textured, noisy background with
// bullseyes pasted at sub-pixel positions (drawn at 4x scale and area-downsampled).

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

namespace pursuit::perception::testing {

// Low-contrast blurred texture in [70, 190], seeded.
inline cv::Mat TexturedBackground(int cols, int rows, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat noise(rows, cols, CV_32FC1);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
  cv::normalize(noise, noise, 70.0, 190.0, cv::NORM_MINMAX);
  cv::Mat out;
  noise.convertTo(out, CV_8UC1);
  return out;
}

struct Target {
  double x = 0.0;  // centre, pixel-index coordinates
  double y = 0.0;
  int size_px = 16;
};

// Pastes bullseyes (same pattern as MakeBullseyeTemplate) at sub-pixel centres: each pixel is
// the mean of 4x4 point samples, with the background sampled from the pixel it covers.
inline cv::Mat PasteTargets(const cv::Mat& background, const std::vector<Target>& targets) {
  constexpr int kScale = 4;
  cv::Mat hi;
  cv::resize(background, hi, cv::Size(), kScale, kScale, cv::INTER_NEAREST);
  hi.convertTo(hi, CV_32FC1);
  for (const Target& t : targets) {
    const double radius = t.size_px / 2.0;
    const int x0 = std::max(0, static_cast<int>(std::floor((t.x - radius - 1) * kScale)));
    const int x1 = std::min(hi.cols, static_cast<int>(std::ceil((t.x + radius + 2) * kScale)));
    const int y0 = std::max(0, static_cast<int>(std::floor((t.y - radius - 1) * kScale)));
    const int y1 = std::min(hi.rows, static_cast<int>(std::ceil((t.y + radius + 2) * kScale)));
    for (int i = y0; i < y1; ++i) {
      for (int j = x0; j < x1; ++j) {
        // Hi-res pixel j's centre in low-res continuous coordinates is (j + 0.5) / 4; the
        // target centre in continuous coordinates is x + 0.5.
        const double dx = (j + 0.5) / kScale - (t.x + 0.5);
        const double dy = (i + 0.5) / kScale - (t.y + 0.5);
        const double r = std::hypot(dx, dy);
        if (r >= radius) continue;
        float grey = 30.0F;
        if (r >= 0.25 * radius && r < 0.55 * radius) grey = 225.0F;
        hi.at<float>(i, j) = grey;
      }
    }
  }
  cv::Mat lo;
  cv::resize(hi, lo, background.size(), 0, 0, cv::INTER_AREA);
  cv::Mat out;
  lo.convertTo(out, CV_8UC1);
  return out;
}

inline cv::Mat AddNoise(const cv::Mat& image, double sigma, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat noise(image.size(), CV_32FC1);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
  cv::Mat f;
  image.convertTo(f, CV_32FC1);
  f += noise;
  cv::Mat out;
  f.convertTo(out, CV_8UC1);
  return out;
}

inline cv::Mat Frame(int cols, int rows, const std::vector<Target>& targets, uint64_t seed,
                     double noise_sigma = 4.0) {
  return AddNoise(PasteTargets(TexturedBackground(cols, rows, seed), targets), noise_sigma,
                  seed + 1000);
}

}  // namespace pursuit::perception::testing
