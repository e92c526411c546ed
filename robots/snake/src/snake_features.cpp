#include "pursuit/robots/snake/snake_features.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pursuit::perception {

std::vector<float> RedRowOneHot(const cv::Mat& bgr, const SnakeFeatureConfig& config) {
  if (bgr.type() != CV_8UC3) {
    throw std::invalid_argument("RedRowOneHot: expected a CV_8UC3 BGR image");
  }
  if (config.row < 0 || config.row >= bgr.rows) {
    throw std::invalid_argument("RedRowOneHot: row " + std::to_string(config.row) +
                                " is outside an image of " + std::to_string(bgr.rows) + " rows");
  }
  std::vector<float> out(static_cast<size_t>(bgr.cols), 0.0F);
  const auto* pixels = bgr.ptr<cv::Vec3b>(config.row);
  for (int c = 0; c < bgr.cols; ++c) {
    const double b = pixels[c][0];
    const double g = pixels[c][1];
    const double r = pixels[c][2];
    const bool red = r >= config.min_red && r >= config.red_ratio * g && r >= config.red_ratio * b;
    out[static_cast<size_t>(c)] = red ? 1.0F : 0.0F;
  }
  return out;
}

std::vector<float> SnakeObservation(const cv::Mat& bgr, std::span<const double> proprioception,
                                    const SnakeFeatureConfig& config) {
  std::vector<float> out = RedRowOneHot(bgr, config);
  out.reserve(out.size() + proprioception.size());
  for (double v : proprioception) {
    if (!std::isfinite(v)) {
      throw std::invalid_argument("SnakeObservation: proprioception must be finite");
    }
    out.push_back(static_cast<float>(v));
  }
  return out;
}

}  // namespace pursuit::perception
