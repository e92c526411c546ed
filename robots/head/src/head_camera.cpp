#include "head_camera.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <numbers>

#include "bullseye_render.hpp"

namespace pursuit::sim {

namespace {
constexpr double kSkyGrey = 128.0;
constexpr double kMinDepthM = 0.02;     // nearer than this a target is not drawn
constexpr float kOffTexture = -1.0e4F;  // a map value outside the texture: sky
}  // namespace

HeadCamera::HeadCamera(const HeadCameraConfig& camera, const BoardConfig& board,
                       double target_radius_m)
    : camera_(camera),
      board_distance_m_(board.distance_m),
      target_radius_m_(target_radius_m),
      focal_px_((camera.width / 2.0) / std::tan(camera.hfov_deg * std::numbers::pi / 360.0)),
      board_(SharedBoardTexture(board, target_radius_m)),
      map_x_(camera.height, camera.width, CV_32FC1),
      map_y_(camera.height, camera.width, CV_32FC1),
      noise_(camera.height, camera.width, CV_16SC1) {}

ImagePoint HeadCamera::Project(const Vec3& p, double joint_angle) const {
  const double c = std::cos(joint_angle);
  const double s = std::sin(joint_angle);
  const double xc = c * p[0] - s * p[2];
  const double zc = s * p[0] + c * p[2];
  ImagePoint out;
  out.depth = zc;
  out.in_front = zc > 0.0;
  if (out.in_front) {
    out.u = camera_.width / 2.0 + focal_px_ * xc / zc;
    out.v = camera_.height / 2.0 - focal_px_ * p[1] / zc;
  }
  return out;
}

bool HeadCamera::InImage(const ImagePoint& p) const {
  return p.in_front && p.u >= 0.0 && p.u < camera_.width && p.v >= 0.0 && p.v < camera_.height;
}

// The camera turns about y only, so a pixel column's ray meets the board at one x and at a depth
// scale shared by the column: X and the scale are computed per column, Y = b * scale per pixel.
void HeadCamera::UpdateMaps(double joint_angle) {
  const double c = std::cos(joint_angle);
  const double s = std::sin(joint_angle);
  const double ppm = board_->px_per_m;
  const int w = camera_.width;
  const int h = camera_.height;
  std::vector<float>& col_x = column_x_;
  std::vector<float>& col_scale = column_scale_;
  col_x.assign(static_cast<size_t>(w), kOffTexture);
  col_scale.assign(static_cast<size_t>(w), 0.0F);
  for (int j = 0; j < w; ++j) {
    const double a = (j + 0.5 - w / 2.0) / focal_px_;  // ray (a, b, 1) in the camera frame
    const double dz = -s * a + c;
    if (dz <= 1e-6) continue;
    const double t = board_distance_m_ / dz;
    const double x = t * (c * a + s);
    col_x[static_cast<size_t>(j)] = static_cast<float>((x + board_->half_width_m) * ppm - 0.5);
    col_scale[static_cast<size_t>(j)] = static_cast<float>(t * ppm / focal_px_);
  }
  const float y0 = static_cast<float>(board_->half_height_m * ppm - 0.5);
  for (int i = 0; i < h; ++i) {
    auto* mx = map_x_.ptr<float>(i);
    auto* my = map_y_.ptr<float>(i);
    const auto b_px = static_cast<float>(h / 2.0 - (i + 0.5));  // b * f, upward positive
    for (int j = 0; j < w; ++j) {
      mx[j] = col_x[static_cast<size_t>(j)];
      my[j] = col_scale[static_cast<size_t>(j)] > 0.0F ? y0 - b_px * col_scale[static_cast<size_t>(j)]
                                                       : kOffTexture;
    }
  }
}

cv::Mat HeadCamera::RenderClean(double joint_angle, std::span<const Vec3> targets) {
  UpdateMaps(joint_angle);
  cv::Mat image;
  cv::remap(board_->image, image, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar(kSkyGrey));
  for (const Vec3& target : targets) {
    const ImagePoint p = Project(target, joint_angle);
    if (!p.in_front || p.depth < kMinDepthM) continue;
    const double radius = focal_px_ * target_radius_m_ / p.depth;
    if (p.u < -radius || p.u > camera_.width + radius || p.v < -radius ||
        p.v > camera_.height + radius) {
      continue;
    }
    DrawBullseye(image, p.u, p.v, radius);
  }
  return image;
}

void HeadCamera::AddNoise(cv::Mat& image, cv::RNG& rng) {
  if (camera_.noise_std <= 0.0) return;
  rng.fill(noise_, cv::RNG::NORMAL, 0.0, camera_.noise_std);
  cv::add(image, noise_, image, cv::noArray(), CV_8U);
}

}  // namespace pursuit::sim
