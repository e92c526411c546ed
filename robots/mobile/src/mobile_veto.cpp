#include "pursuit/robots/mobile/mobile_veto.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace pursuit::sim {

namespace {
constexpr double kConeRad = 60.0 * std::numbers::pi / 180.0;
constexpr double kMovingMps = 0.02;  // slower than this the robot is not moving
}  // namespace

VetoedAction ApplyVeto(double T, double R, std::span<const double> ir, double measured_t,
                       const IrRingConfig& ring, const MobileDriveConfig& drive) {
  VetoedAction out{T, R, false};
  if (ir.empty() || std::abs(T) < kMovingMps) return out;
  const double heading = T > 0.0 ? 0.0 : std::numbers::pi;
  double nearest = std::numeric_limits<double>::infinity();
  double left = 0.0, right = 0.0;  // free range on each side of the heading
  const int n = static_cast<int>(ir.size());
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n;
    double off = std::remainder(a - heading, 2.0 * std::numbers::pi);
    if (std::abs(off) <= kConeRad) nearest = std::min(nearest, ir[k]);
    const double side = std::sin(a);  // > 0: left of the robot
    if (side > 1e-9) left += ir[k];
    if (side < -1e-9) right += ir[k];
  }
  const double speed = T > 0.0 ? std::max(0.0, measured_t) : std::max(0.0, -measured_t);
  const double stopping = speed * speed / (2.0 * drive.max_translation_accel);
  if (nearest >= ring.veto_distance_m + stopping) return out;
  out.vetoed = true;
  out.T = 0.0;
  out.R = left >= right ? ring.veto_rotation_radps : -ring.veto_rotation_radps;
  return out;
}

}  // namespace pursuit::sim
