#include "snake_camera.hpp"

#include <algorithm>
#include <cmath>

namespace pursuit::sim {

namespace {
using V3 = std::array<double, 3>;

V3 Add(const V3& a, const V3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V3 Sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 Scale(const V3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double Dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

cv::Vec3b Bgr(const std::array<int, 3>& rgb, double shade = 1.0) {
  auto channel = [shade](int v) {
    return cv::saturate_cast<uchar>(std::lround(static_cast<double>(v) * shade));
  };
  return {channel(rgb[2]), channel(rgb[1]), channel(rgb[0])};
}
}  // namespace

SnakeCamera::SnakeCamera(const SnakeCameraConfig& config, double target_radius_m)
    : config_(config),
      radius_(target_radius_m),
      focal_px_(config.width / 2.0 / std::tan(config.hfov_deg * kSnakeDegToRad / 2.0)) {}

void SnakeCamera::Render(const SnakePose& head, const V3& target_centre, cv::Mat& image) const {
  image.create(config_.height, config_.width, CV_8UC3);
  const auto& r = head.rotation;
  const V3 body_x{r[0], r[3], r[6]};
  const V3 body_y{r[1], r[4], r[7]};
  const V3 body_z{r[2], r[5], r[8]};
  const V3 origin =
      Add(head.position, Add(Scale(body_x, config_.forward_m), Scale(body_z, config_.up_m)));
  // Pitch (positive down) turns the optical axis about the body's y axis.
  const double pitch = config_.pitch_deg * kSnakeDegToRad;
  const V3 forward = Sub(Scale(body_x, std::cos(pitch)), Scale(body_z, std::sin(pitch)));
  const V3 up = Add(Scale(body_z, std::cos(pitch)), Scale(body_x, std::sin(pitch)));
  const V3 left = body_y;

  const cv::Vec3b ground = Bgr(config_.ground_rgb);
  const cv::Vec3b sky = Bgr(config_.sky_rgb);
  const V3 to_origin = Sub(origin, target_centre);
  const double c_term = Dot(to_origin, to_origin) - radius_ * radius_;
  const double far = config_.far_clip_m;
  const double half_w = config_.width / 2.0;
  const double half_h = config_.height / 2.0;

  for (int row = 0; row < config_.height; ++row) {
    const double v = (half_h - (row + 0.5)) / focal_px_;  // + is up
    auto* out = image.ptr<cv::Vec3b>(row);
    for (int col = 0; col < config_.width; ++col) {
      const double u = (col + 0.5 - half_w) / focal_px_;  // + is right
      // Unnormalised so that the ray parameter is the depth along the optical axis.
      const V3 d = Add(forward, Add(Scale(left, -u), Scale(up, v)));
      double best = far;
      cv::Vec3b colour = sky;
      if (d[2] < 0.0) {
        const double t = -origin[2] / d[2];
        if (t > 0.0 && t <= best) {
          best = t;
          colour = ground;
        }
      }
      const double a = Dot(d, d);
      const double b = Dot(d, to_origin);
      const double disc = b * b - a * c_term;
      if (disc >= 0.0) {
        const double t = (-b - std::sqrt(disc)) / a;
        if (t > 0.0 && t <= best) {
          const V3 hit = Add(origin, Scale(d, t));
          const V3 normal = Scale(Sub(hit, target_centre), 1.0 / radius_);
          // Lambert from a light above and behind the camera; never darker than 60%.
          const double light = std::max(0.0, 0.8 * normal[2] - 0.6 * Dot(normal, forward));
          colour = Bgr(config_.target_rgb, 0.6 + 0.4 * std::min(1.0, light));
        }
      }
      out[col] = colour;
    }
  }
}

}  // namespace pursuit::sim
