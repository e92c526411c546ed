#pragma once
// The head's camera: an ideal pinhole at the origin, rotated by the joint angle about +y.
//   focal length f = (width/2) / tan(hfov/2), principal point at the image centre;
//   camera frame: x right, y up, z forward; continuous image coordinates (u right, v down), pixel
//   (i, j) covering [j, j+1) x [i, i+1), so u = width/2 + f*x/z and v = height/2 - f*y/z.
// A frame is: the board (plane z = board.distance_m, a remap of its texture along each pixel's
// ray; flat grey where the ray misses it), then the moving targets' bullseyes (radius
// f*R/depth), then additive Gaussian noise saturated to 8 bits.

#include <opencv2/core.hpp>

#include <memory>
#include <span>
#include <vector>

#include "board_texture.hpp"
#include "head_world.hpp"
#include "pursuit/robots/head/head_config.hpp"

namespace pursuit::sim {

struct ImagePoint {
  double u = 0.0;      // continuous image coordinates
  double v = 0.0;
  double depth = 0.0;  // along the optical axis (camera z), metres
  bool in_front = false;
};

class HeadCamera {
 public:
  HeadCamera(const HeadCameraConfig& camera, const BoardConfig& board, double target_radius_m);

  double FocalLengthPx() const { return focal_px_; }
  int Width() const { return camera_.width; }
  int Height() const { return camera_.height; }

  ImagePoint Project(const Vec3& world_point, double joint_angle) const;
  // True when the projection is in front of the camera and inside the image.
  bool InImage(const ImagePoint& p) const;

  // Noise-free frame at `joint_angle` with a bullseye at each of `targets` (world points).
  cv::Mat RenderClean(double joint_angle, std::span<const Vec3> targets);
  // Adds N(0, noise_std) per pixel, saturating to [0, 255].
  void AddNoise(cv::Mat& image, cv::RNG& rng);

 private:
  void UpdateMaps(double joint_angle);

  HeadCameraConfig camera_;
  double board_distance_m_;
  double target_radius_m_;
  double focal_px_;
  std::shared_ptr<const BoardTexture> board_;  // shared by every env with this board
  cv::Mat map_x_;  // CV_32FC1 texture coordinates per pixel, for cv::remap
  cv::Mat map_y_;
  cv::Mat noise_;  // CV_16SC1 scratch
  std::vector<float> column_x_;      // per column: the ray's board x in texture pixels
  std::vector<float> column_scale_;  // per column: texture pixels per image pixel of height
};

}  // namespace pursuit::sim
