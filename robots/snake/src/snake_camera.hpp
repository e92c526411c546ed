#pragma once
// The snake's vision sensor: a pinhole camera ray-casting one ray per pixel centre against the
// ground plane z = 0 and one sphere (the target), nearest hit within the far clip (depth along
// the optical axis), else sky. 1024 rays at 32x32: a few microseconds.

#include <opencv2/core.hpp>

#include <array>

#include "pursuit/robots/snake/snake_config.hpp"
#include "snake_world.hpp"

namespace pursuit::sim {

class SnakeCamera {
 public:
  SnakeCamera(const SnakeCameraConfig& config, double target_radius_m);

  // Camera pose from the head link's pose (mount offset and pitch applied).
  void Render(const SnakePose& head, const std::array<double, 3>& target_centre,
              cv::Mat& image) const;
  double FocalLengthPx() const { return focal_px_; }

 private:
  SnakeCameraConfig config_;
  double radius_;
  double focal_px_;
};

}  // namespace pursuit::sim
