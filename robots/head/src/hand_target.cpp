#include "hand_target.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pursuit::sim {

namespace {
// Control-step times are multiples of 1/control_hz computed in floating point; a step that lands
// on a hold boundary counts as the next position.
constexpr double kBoundaryTolerance = 1e-9;
}  // namespace

HandTarget::HandTarget(const HandTargetConfig& config, std::mt19937_64& rng) : config_(config) {
  for (double deg : config_.bearings_deg) order_rad_.push_back(deg * std::numbers::pi / 180.0);
  if (config_.shuffle) std::shuffle(order_rad_.begin(), order_rad_.end(), rng);
}

int HandTarget::IndexAt(double time_s) const {
  const auto hold = static_cast<long long>(std::floor(time_s / config_.hold_s + kBoundaryTolerance));
  const auto n = static_cast<long long>(order_rad_.size());
  return static_cast<int>(((hold % n) + n) % n);
}

double HandTarget::BearingAt(double time_s) const {
  return order_rad_[static_cast<size_t>(IndexAt(time_s))];
}

Vec3 HandTarget::PositionAt(double time_s) const {
  const double bearing = BearingAt(time_s);
  return {config_.distance_m * std::tan(bearing), config_.height_m, config_.distance_m};
}

}  // namespace pursuit::sim
