#pragma once
// The snake's observation (seed 002 §4.1.3): one row of the 32x32 vision-sensor image, one-hot
// encoded as 1 where the pixel is the red target and 0 for ground or sky, followed by the
// proprioception (8 joint angles, 8 target angles, head speed): 32 + 17 = 49 values.
//
// Which row: "the first line above the ground". The simulator's camera (pursuit::sim,
// SnakeCameraConfig) is level at 0.1 m, so the horizon lies between rows 15 and 16 (0 = top) and
// row 15 is the first row whose rays rise above the horizon: it never shows the ground and shows
// the sphere (radius 0.5 m, top at 1 m) at every distance up to the 15 m far clip (row 15's ray
// is 0.57 m high there). A camera pitched or mounted differently needs a different row.

#include <opencv2/core.hpp>

#include <span>
#include <vector>

namespace pursuit::perception {

struct SnakeFeatureConfig {
  int row = 15;  // image row used (0 = top)
  // A pixel is red when R >= min_red and R >= red_ratio * G and R >= red_ratio * B.
  int min_red = 100;
  double red_ratio = 2.0;
};

// 1/0 per pixel of the configured row of a CV_8UC3 BGR image. Throws std::invalid_argument for
// another image type or a row outside the image.
std::vector<float> RedRowOneHot(const cv::Mat& bgr, const SnakeFeatureConfig& config = {});

// RedRowOneHot(image) followed by the proprioception, as floats (49 values for the default
// 32-pixel row and 17 proprioception values). Throws std::invalid_argument as RedRowOneHot does,
// or when a proprioception value is not finite.
std::vector<float> SnakeObservation(const cv::Mat& bgr, std::span<const double> proprioception,
                                    const SnakeFeatureConfig& config = {});

}  // namespace pursuit::perception
