#pragma once
// The verge joint's velocity servo, as pure functions of the joint state (no ODE here):
//   command --clip +-max_velocity--> --slow zone near the stop being approached--> target
//   servo velocity --ramp by at most max_acceleration*dt per physics substep--> target
// HeadWorld feeds the ramped velocity to ODE's hinge motor (dParamVel, dParamFMax).

#include "pursuit/robots/head/head_config.hpp"

namespace pursuit::sim {

// Clips a (finite) velocity command to +-max_velocity.
double ClipVelocityCommand(double command, const HeadJointConfig& joint);

// Largest speed allowed for motion with the sign of `velocity` at joint angle `angle`: max_velocity
// away from the stops, falling linearly to 20% of it at the stop that the motion approaches.
// Motion away from a stop is never slowed.
double SlowZoneCeiling(double angle, double velocity, const HeadJointConfig& joint);

// `velocity` with its magnitude limited to SlowZoneCeiling.
double LimitBySlowZone(double velocity, double angle, const HeadJointConfig& joint);

// Moves `current` toward `target` by at most `max_step`.
double RampToward(double current, double target, double max_step);

}  // namespace pursuit::sim
