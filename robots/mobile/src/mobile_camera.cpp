#include "mobile_camera.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace pursuit::sim {

namespace {

using Vec = std::array<double, 3>;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kTextureTexels = 256;
constexpr double kTexelsPerM = 100.0;
constexpr double kNoHit = std::numeric_limits<double>::infinity();

double Dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec RotateZ(const Vec& v, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]};
}

struct Hit {
  double t = kNoHit;
  Vec normal{0, 0, 1};
  Bgr bgr{};
  bool floor = false;
};

// Ray o + t d against the box [x0, x1] x [y0, y1] x [0, h] (slabs).
void HitBox(const WallBox& b, const Vec& o, const Vec& d, Hit& best) {
  double t0 = 0.0, t1 = best.t;
  int axis = -1;
  double sign = 0.0;
  const double lo[3] = {b.x0, b.y0, 0.0};
  const double hi[3] = {b.x1, b.y1, b.height};
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < lo[k] || o[k] > hi[k]) return;
      continue;
    }
    double ta = (lo[k] - o[k]) / d[k];
    double tb = (hi[k] - o[k]) / d[k];
    double s = -1.0;
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1.0;
    }
    if (ta > t0) {
      t0 = ta;
      axis = k;
      sign = s;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return;
  }
  if (axis < 0 || t0 >= best.t) return;  // inside the box, or farther than what was hit
  best.t = t0;
  best.normal = {0, 0, 0};
  best.normal[axis] = sign;
  best.bgr = b.bgr;
  best.floor = false;
}

void HitColumn(const Column& c, const Vec& o, const Vec& d, Hit& best) {
  // Side: |(o + t d - c)_xy| = r.
  const double ox = o[0] - c.x, oy = o[1] - c.y;
  const double a = d[0] * d[0] + d[1] * d[1];
  if (a > 1e-12) {
    const double b = ox * d[0] + oy * d[1];
    const double k = ox * ox + oy * oy - c.radius * c.radius;
    const double disc = b * b - a * k;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / a;
      const double z = o[2] + t * d[2];
      if (t > 0.0 && t < best.t && z >= 0.0 && z <= c.height) {
        best.t = t;
        best.normal = {(ox + t * d[0]) / c.radius, (oy + t * d[1]) / c.radius, 0.0};
        best.bgr = c.bgr;
        best.floor = false;
      }
    }
  }
  // Top: the disc z = height.
  if (std::abs(d[2]) > 1e-12) {
    const double t = (c.height - o[2]) / d[2];
    if (t > 0.0 && t < best.t) {
      const double x = ox + t * d[0], y = oy + t * d[1];
      if (x * x + y * y <= c.radius * c.radius) {
        best.t = t;
        best.normal = {0, 0, 1};
        best.bgr = c.bgr;
        best.floor = false;
      }
    }
  }
}

}  // namespace

MobileCamera::MobileCamera(const MobileCameraConfig& config, unsigned long texture_seed)
    : config_(config),
      focal_px_((config.width / 2.0) / std::tan(config.hfov_deg * kDeg / 2.0)) {
  cv::RNG rng(texture_seed);
  texture_.create(kTextureTexels, kTextureTexels, CV_32F);
  rng.fill(texture_, cv::RNG::NORMAL, 0.0, 1.0);
  // A carpet's pile: blobs of about 2 cm, wrapped so the tile repeats without a seam.
  // (GaussianBlur has no BORDER_WRAP: blur a wrapped copy and keep its middle.)
  constexpr int kPad = 8;
  cv::Mat padded;
  cv::copyMakeBorder(texture_, padded, kPad, kPad, kPad, kPad, cv::BORDER_WRAP);
  cv::GaussianBlur(padded, padded, cv::Size(0, 0), 1.5, 1.5);
  texture_ = padded(cv::Rect(kPad, kPad, kTextureTexels, kTextureTexels)).clone();
  cv::Scalar mean, stddev;
  cv::meanStdDev(texture_, mean, stddev);
  texture_ = (texture_ - mean[0]) / std::max(stddev[0], 1e-9);
}

MobileCamera::Frame MobileCamera::FrameAt(const MobilePose& pose) const {
  const double p = config_.pitch_deg * kDeg;
  const double roll = config_.roll_offset_deg * kDeg;
  const Vec forward{std::cos(p), 0.0, -std::sin(p)};
  const Vec up0{std::sin(p), 0.0, std::cos(p)};
  const Vec left0{0.0, 1.0, 0.0};
  // Rolled clockwise as seen from behind: up tips to the right (towards -left).
  Vec up, left;
  for (int k = 0; k < 3; ++k) {
    up[k] = std::cos(roll) * up0[k] - std::sin(roll) * left0[k];
    left[k] = std::cos(roll) * left0[k] + std::sin(roll) * up0[k];
  }
  const double yaw = pose.yaw + config_.yaw_offset_deg * kDeg;
  Frame f;
  const Vec mount = RotateZ({config_.forward_m, 0.0, 0.0}, pose.yaw);
  f.origin = {pose.x + mount[0], pose.y + mount[1], config_.height_m};
  f.forward = RotateZ(forward, yaw);
  f.left = RotateZ(left, yaw);
  f.up = RotateZ(up, yaw);
  return f;
}

std::array<double, 3> MobileCamera::RayThrough(const Frame& f, double u, double v) const {
  const double a = -(u - (config_.width - 1) / 2.0) / focal_px_;
  const double b = -(v - (config_.height - 1) / 2.0) / focal_px_;
  return {f.forward[0] + a * f.left[0] + b * f.up[0], f.forward[1] + a * f.left[1] + b * f.up[1],
          f.forward[2] + a * f.left[2] + b * f.up[2]};
}

cv::Mat MobileCamera::Render(const Office& office, const MobilePose& pose) const {
  const Frame f = FrameAt(pose);
  cv::Mat image(config_.height, config_.width, CV_8UC3);
  const Vec light_dir{0.45, 0.3, 0.84};  // a ceiling light, slightly to one side
  for (int v = 0; v < config_.height; ++v) {
    auto* row = image.ptr<cv::Vec3b>(v);
    for (int u = 0; u < config_.width; ++u) {
      const Vec d = RayThrough(f, u, v);
      Hit hit;
      if (d[2] < -1e-9) {
        hit.t = -f.origin[2] / d[2];
        hit.floor = true;
      }
      for (const auto& w : office.walls) HitBox(w, f.origin, d, hit);
      for (const auto& c : office.columns) HitColumn(c, f.origin, d, hit);
      for (const auto& c : office.objects) HitColumn(c, f.origin, d, hit);
      cv::Vec3b& px = row[u];
      if (!std::isfinite(hit.t)) {  // above every wall: the ceiling
        px = cv::Vec3b(90, 90, 90);
        continue;
      }
      const double x = f.origin[0] + hit.t * d[0];
      const double y = f.origin[1] + hit.t * d[1];
      const double light = LightAt(office, x, y);
      double shade[3];
      if (hit.floor) {
        const int tu = ((static_cast<int>(std::floor(x * kTexelsPerM)) % kTextureTexels) +
                        kTextureTexels) % kTextureTexels;
        const int tv = ((static_cast<int>(std::floor(y * kTexelsPerM)) % kTextureTexels) +
                        kTextureTexels) % kTextureTexels;
        const double grain = office.carpet_texture * texture_.at<float>(tv, tu);
        for (int k = 0; k < 3; ++k) shade[k] = (office.carpet_bgr[k] + grain) * light;
      } else {
        // Offices are lit diffusely from above: a wall is a little darker than the carpet's
        // lighting, turned towards the light a little brighter.
        const double lambert = 0.8 + 0.2 * std::max(0.0, Dot(hit.normal, light_dir));
        for (int k = 0; k < 3; ++k) shade[k] = hit.bgr[k] * lambert * light;
      }
      px = cv::Vec3b(cv::saturate_cast<uchar>(shade[0]), cv::saturate_cast<uchar>(shade[1]),
                     cv::saturate_cast<uchar>(shade[2]));
    }
  }
  return image;
}

void MobileCamera::AddNoise(cv::Mat& image, cv::RNG& rng) const {
  if (config_.noise_std <= 0.0) return;
  cv::Mat noise(image.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, config_.noise_std);
  cv::Mat wide;
  image.convertTo(wide, CV_16SC3);
  wide += noise;
  wide.convertTo(image, CV_8UC3);
}

std::optional<PixelPoint> MobileCamera::Project(const MobilePose& pose, double x, double y,
                                                double z) const {
  const Frame f = FrameAt(pose);
  const Vec rel{x - f.origin[0], y - f.origin[1], z - f.origin[2]};
  const double depth = Dot(rel, f.forward);
  if (depth <= 1e-6) return std::nullopt;
  PixelPoint p;
  p.u = (config_.width - 1) / 2.0 - focal_px_ * Dot(rel, f.left) / depth;
  p.v = (config_.height - 1) / 2.0 - focal_px_ * Dot(rel, f.up) / depth;
  p.depth_m = depth;
  return p;
}

bool MobileCamera::InImage(const PixelPoint& p, double margin) const {
  return p.u >= margin && p.u <= config_.width - 1 - margin && p.v >= margin &&
         p.v <= config_.height - 1 - margin;
}

std::optional<std::array<double, 2>> MobileCamera::FloorPointAt(const MobilePose& pose, double u,
                                                                double v) const {
  const Frame f = FrameAt(pose);
  const Vec d = RayThrough(f, u, v);
  if (d[2] >= -1e-9) return std::nullopt;
  const double t = -f.origin[2] / d[2];
  return std::array<double, 2>{f.origin[0] + t * d[0], f.origin[1] + t * d[1]};
}

bool MobileCamera::Occluded(const Office& office, const MobilePose& pose, double x, double y,
                            double z) const {
  const Frame f = FrameAt(pose);
  const Vec d{x - f.origin[0], y - f.origin[1], z - f.origin[2]};
  Hit hit;
  hit.t = 1.0;  // the point itself
  for (const auto& w : office.walls) HitBox(w, f.origin, d, hit);
  for (const auto& c : office.columns) HitColumn(c, f.origin, d, hit);
  return hit.t < 1.0 - 1e-6;
}

}  // namespace pursuit::sim
