#include "pursuit/robots/head/head_controllers.hpp"

#include <algorithm>
#include <cmath>

namespace pursuit::learn {

namespace {
struct HeadState {
  double theta_dot;
  double error_rad;
  bool visible;
};

HeadState Decode(const Matrix& obs, Eigen::Index row, double focal_px) {
  return {obs(row, 1), std::atan(obs(row, 2) / focal_px), obs(row, 4) > 0.5};
}
}  // namespace

Matrix TpmController::Act(const Matrix& observations) {
  const double a = config_.acceleration;
  const double dt = config_.head.control_period_s;
  const double ceiling = std::min(config_.ceiling_velocity, config_.head.max_velocity);
  Matrix actions(observations.rows(), 1);
  for (Eigen::Index i = 0; i < observations.rows(); ++i) {
    const HeadState s = Decode(observations, i, config_.head.focal_px);
    double desired = 0.0;  // lost target or inside the deadband: come to rest
    if (s.visible && std::abs(s.error_rad) > config_.deadband_rad) {
      // Fastest speed from which a deceleration of `a` still stops at the target.
      const double stopping = std::sqrt(2.0 * a * std::abs(s.error_rad));
      desired = std::copysign(std::min(ceiling, stopping), s.error_rad);
    }
    // Fixed acceleration towards the desired velocity: the ramps of the trapezoid.
    actions(i, 0) = std::clamp(desired, s.theta_dot - a * dt, s.theta_dot + a * dt);
  }
  return actions;
}

Matrix ProportionalController::Act(const Matrix& observations) {
  Matrix actions(observations.rows(), 1);
  const double v_max = config_.head.max_velocity;
  for (Eigen::Index i = 0; i < observations.rows(); ++i) {
    const HeadState s = Decode(observations, i, config_.head.focal_px);
    actions(i, 0) = s.visible ? std::clamp(config_.gain * s.error_rad, -v_max, v_max) : 0.0;
  }
  return actions;
}

}  // namespace pursuit::learn
