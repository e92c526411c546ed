#pragma once
// Helpers for the head world tests: ground-truth lookup and an independent bullseye finder.

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include "pursuit/sim/env.hpp"
#include "pursuit/robots/head/head_env.hpp"

namespace pursuit::sim::testing {

inline double Truth(const Env& env, const std::string& name) {
  for (const auto& [key, value] : env.GroundTruth()) {
    if (key == name) return value;
  }
  throw std::out_of_range("no ground truth named " + name);
}

inline double Term(const StepOutcome& out, const std::string& name) {
  for (const auto& [key, value] : out.terms) {
    if (key == name) return value;
  }
  throw std::out_of_range("no reward term named " + name);
}

inline double Step(Env& env, double action) {
  const double a[1] = {action};
  return env.Step(a).reward;
}

// A bullseye of radius `radius` px on grey 128, drawn by 8x8 supersampling, centred in an odd
// square template (centre pixel index (n-1)/2).
inline cv::Mat BullseyeTemplate(double radius) {
  const int half = static_cast<int>(std::ceil(radius)) + 2;
  const int n = 2 * half + 1;
  cv::Mat t(n, n, CV_8UC1);
  constexpr int kS = 8;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double sum = 0.0;
      for (int a = 0; a < kS; ++a) {
        for (int b = 0; b < kS; ++b) {
          const double dy = i + (a + 0.5) / kS - n / 2.0;
          const double dx = j + (b + 0.5) / kS - n / 2.0;
          const double r = std::hypot(dx, dy) / radius;
          double g = 128.0;
          if (r < 1.0) g = (r >= 0.25 && r < 0.55) ? 225.0 : 30.0;
          sum += g;
        }
      }
      t.at<uint8_t>(i, j) = cv::saturate_cast<uint8_t>(sum / (kS * kS));
    }
  }
  return t;
}

struct Found {
  double x = 0.0;  // pixel-index coordinates of the centre
  double y = 0.0;
  double score = 0.0;
};

// Best TM_CCOEFF_NORMED match over the whole image, refined by a parabola through neighbours.
inline Found FindBullseye(const cv::Mat& image, double radius) {
  const cv::Mat templ = BullseyeTemplate(radius);
  cv::Mat score;
  cv::matchTemplate(image, templ, score, cv::TM_CCOEFF_NORMED);
  double best = 0.0;
  cv::Point at;
  cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
  auto refine = [&](int dx, int dy) {
    const cv::Point lo(at.x - dx, at.y - dy);
    const cv::Point hi(at.x + dx, at.y + dy);
    if (lo.x < 0 || lo.y < 0 || hi.x >= score.cols || hi.y >= score.rows) return 0.0;
    const double a = score.at<float>(lo);
    const double b = score.at<float>(at);
    const double c = score.at<float>(hi);
    const double denom = a - 2.0 * b + c;
    return denom < 0.0 ? 0.5 * (a - c) / denom : 0.0;
  };
  const double half = (templ.cols - 1) / 2.0;
  return {at.x + half + refine(1, 0), at.y + half + refine(0, 1), best};
}

}  // namespace pursuit::sim::testing
