#pragma once
// The forward-down colour camera, rendered by casting one ray per pixel into the office (floor,
// wall boxes, cylinders with their tops): a pinhole with square pixels, the carpet textured and
// every surface lit by the corridor lighting at its floor position. The same geometry projects
// world points for ground truth (where a target is in the image).

#include <opencv2/core.hpp>

#include <array>
#include <optional>

#include "office.hpp"
#include "pursuit/robots/mobile/mobile_config.hpp"

namespace pursuit::sim {

struct MobilePose {
  double x = 0, y = 0, yaw = 0;
};

struct PixelPoint {
  double u = 0, v = 0;
  double depth_m = 0;  // along the optical axis
};

class MobileCamera {
 public:
  // `texture_seed` draws the carpet's texture (a 2.56 m tile at 1 cm per texel).
  MobileCamera(const MobileCameraConfig& config, unsigned long texture_seed);

  double FocalPx() const { return focal_px_; }
  // Renders the view from `pose` (CV_8UC3, BGR) without noise; `objects` are those still there.
  cv::Mat Render(const Office& office, const MobilePose& pose) const;
  void AddNoise(cv::Mat& image, cv::RNG& rng) const;
  // Where world point (x, y, z) appears, or nullopt behind the camera.
  std::optional<PixelPoint> Project(const MobilePose& pose, double x, double y, double z) const;
  // Whether (u, v) lies in the image, `margin` pixels inside its border.
  bool InImage(const PixelPoint& p, double margin = 0.0) const;
  // The floor point seen at pixel (u, v), or nullopt where the ray does not reach the floor.
  std::optional<std::array<double, 2>> FloorPointAt(const MobilePose& pose, double u,
                                                    double v) const;
  // Whether anything that collides or a wall stands between the camera and world point p.
  bool Occluded(const Office& office, const MobilePose& pose, double x, double y, double z) const;
  const MobileCameraConfig& Config() const { return config_; }

 private:
  struct Frame {
    std::array<double, 3> origin, forward, left, up;
  };
  Frame FrameAt(const MobilePose& pose) const;
  std::array<double, 3> RayThrough(const Frame& f, double u, double v) const;

  MobileCameraConfig config_;
  double focal_px_;
  cv::Mat texture_;  // CV_32F, unit std
};

}  // namespace pursuit::sim
