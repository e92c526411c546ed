#include "head_servo.hpp"

#include <algorithm>
#include <cmath>

namespace pursuit::sim {

namespace {
constexpr double kStopSpeedFraction = 0.2;  // ceiling at the stop, as a fraction of max_velocity
}  // namespace

double ClipVelocityCommand(double command, const HeadJointConfig& joint) {
  return std::clamp(command, -joint.max_velocity, joint.max_velocity);
}

double SlowZoneCeiling(double angle, double velocity, const HeadJointConfig& joint) {
  if (joint.slow_zone <= 0.0 || velocity == 0.0) return joint.max_velocity;
  const double to_stop = velocity > 0.0 ? joint.upper_limit - angle : angle - joint.lower_limit;
  if (to_stop >= joint.slow_zone) return joint.max_velocity;
  const double fraction = std::max(0.0, to_stop) / joint.slow_zone;  // 1 at the zone's edge
  return joint.max_velocity * (kStopSpeedFraction + (1.0 - kStopSpeedFraction) * fraction);
}

double LimitBySlowZone(double velocity, double angle, const HeadJointConfig& joint) {
  const double ceiling = SlowZoneCeiling(angle, velocity, joint);
  return std::clamp(velocity, -ceiling, ceiling);
}

double RampToward(double current, double target, double max_step) {
  return current + std::clamp(target - current, -max_step, max_step);
}

}  // namespace pursuit::sim
