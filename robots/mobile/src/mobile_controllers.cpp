#include "pursuit/robots/mobile/mobile_controllers.hpp"

#include <algorithm>
#include <cmath>

#include "mobile_camera.hpp"
#include "pursuit/robots/mobile/carpet_grid.hpp"
#include "pursuit/robots/mobile/mobile_observation.hpp"

namespace pursuit::learn {

namespace {

using perception::kCarpetCols;
using perception::kCarpetRows;

std::pair<double, double> Wander(const MobileControllerConfig& c, const Eigen::RowVectorXd& o) {
  int best_col = -1, best_len = 0;
  for (int col = 0; col < kCarpetCols; ++col) {
    int len = 0;
    for (int row = kCarpetRows - 1; row >= 0; --row) {
      if (o[kMobileGrid + row * kCarpetCols + col] > c.carpet_threshold) break;
      ++len;
    }
    const int centre = kCarpetCols / 2;
    // Longer wins; a tie goes to the column nearer the centre (less turning).
    if (len > best_len ||
        (len == best_len && len > 0 && std::abs(col - centre) < std::abs(best_col - centre))) {
      best_len = len;
      best_col = col;
    }
  }
  if (best_len == 0) return {0.0, 0.6 * c.max_rotation_radps};  // no carpet: turn on the spot
  const double offset = (best_col - kCarpetCols / 2) / static_cast<double>(kCarpetCols / 2);
  const double T = c.max_translation_mps * (best_len / static_cast<double>(kCarpetRows)) *
                   (1.0 - 0.6 * std::abs(offset));
  const double R = -offset * 0.7 * c.max_rotation_radps;  // column 0 is on the left: turn left
  return {T, R};
}

class HardwiredWander final : public Policy {
 public:
  explicit HardwiredWander(MobileControllerConfig c) : c_(std::move(c)) {}
  std::string Name() const override { return "hardwired-wander"; }
  int ObservationSize() const override { return kMobileObservationSize; }
  int ActionSize() const override { return 2; }
  Matrix Act(const Matrix& obs) override {
    Matrix a(obs.rows(), 2);
    for (Eigen::Index i = 0; i < obs.rows(); ++i) {
      const auto [T, R] = Wander(c_, obs.row(i));
      a(i, 0) = T / c_.max_translation_mps;  // fractions of the bounds (mobile_env.hpp)
      a(i, 1) = R / c_.max_rotation_radps;
    }
    return a;
  }

 private:
  MobileControllerConfig c_;
};

// PD control of floor distance and bearing. A policy answers batches of rows from many envs with
// no env identity, so it keeps no state per env: the derivative comes from the target's pixel
// velocity in the observation, and there is no integral term (the seed's PID had one).
class HardwiredServo final : public Policy {
 public:
  explicit HardwiredServo(MobileControllerConfig c, bool wander_when_lost)
      : c_(std::move(c)), camera_(Nominal(c_.camera), 0), wander_(wander_when_lost) {
    const double goal_u = 0.5 * (c_.camera.width - 1);
    const double goal_v = c_.goal_row_frac * (c_.camera.height - 1);
    const auto goal = camera_.FloorPointAt({}, goal_u, goal_v);
    goal_distance_ = goal ? std::hypot((*goal)[0], (*goal)[1]) : 0.8;
  }
  std::string Name() const override { return wander_ ? "hardwired" : "hardwired-servo"; }
  int ObservationSize() const override { return kMobileObservationSize; }
  int ActionSize() const override { return 2; }
  Matrix Act(const Matrix& obs) override {
    Matrix a(obs.rows(), 2);
    for (Eigen::Index i = 0; i < obs.rows(); ++i) {
      const auto [T, R] = Servo(obs.row(i));
      a(i, 0) = T / c_.max_translation_mps;  // fractions of the bounds (mobile_env.hpp)
      a(i, 1) = R / c_.max_rotation_radps;
    }
    return a;
  }

 private:
  static sim::MobileCameraConfig Nominal(sim::MobileCameraConfig c) {
    c.yaw_offset_deg = 0.0;  // the calibration does not know of a misalignment
    c.roll_offset_deg = 0.0;
    return c;
  }
  // Distance and bearing of the floor point seen at pixel (u, v), robot frame.
  bool Locate(double u, double v, double& distance, double& bearing) const {
    const auto p = camera_.FloorPointAt({}, u, v);
    if (!p) return false;
    distance = std::hypot((*p)[0], (*p)[1]);
    bearing = std::atan2((*p)[1], (*p)[0]);
    return true;
  }
  std::pair<double, double> Servo(const Eigen::RowVectorXd& o) {
    if (o[kMobileTracking] < 0.5) return wander_ ? Wander(c_, o) : std::pair{0.0, 0.0};
    const double half_w = c_.camera.width / 2.0, half_h = c_.camera.height / 2.0;
    const double goal_u = 0.5 * (c_.camera.width - 1);
    const double goal_v = c_.goal_row_frac * (c_.camera.height - 1);
    const double u = goal_u + o[kMobileX] * half_w, v = goal_v + o[kMobileY] * half_h;
    double distance = 0, bearing = 0;
    if (!Locate(u, v, distance, bearing)) return {0.0, 0.0};
    // The derivative from the pixel velocity (per frame x 10): the previous frame's position.
    const double pu = u - o[kMobileDx] / kMobilePixelVelocityScale * half_w;
    const double pv = v - o[kMobileDy] / kMobilePixelVelocityScale * half_h;
    double pd = distance, pb = bearing;
    Locate(pu, pv, pd, pb);
    const double dt = c_.control_period_s;
    const double e = distance - goal_distance_;
    const double de = (distance - pd) / dt;
    const double db = (bearing - pb) / dt;
    double T = c_.kp_distance * e + c_.kd_distance * de;
    T *= std::max(0.0, std::cos(bearing));  // turn first when the target is well to the side
    const double R = c_.kp_bearing * bearing + c_.kd_bearing * db;
    return {std::clamp(T, -c_.max_translation_mps, c_.max_translation_mps),
            std::clamp(R, -c_.max_rotation_radps, c_.max_rotation_radps)};
  }

  MobileControllerConfig c_;
  sim::MobileCamera camera_;
  bool wander_;
  double goal_distance_ = 0.8;
};

}  // namespace

std::unique_ptr<Policy> MakeHardwiredWander(const MobileControllerConfig& config) {
  return std::make_unique<HardwiredWander>(config);
}
std::unique_ptr<Policy> MakeHardwiredServo(const MobileControllerConfig& config) {
  return std::make_unique<HardwiredServo>(config, false);
}
std::unique_ptr<Policy> MakeHardwired(const MobileControllerConfig& config) {
  return std::make_unique<HardwiredServo>(config, true);
}

}  // namespace pursuit::learn
