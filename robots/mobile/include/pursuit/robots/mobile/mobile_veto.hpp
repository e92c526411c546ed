#pragma once
// The infra-red safety veto (seed 001 §4): an action that would drive the robot into something
// the ring sees is replaced by the hard-wired one (stop and turn towards the freer side). "Would
// collide" is: moving in the action's direction, the nearest beam within 60 degrees of that
// direction reads less than the veto distance plus the distance the drive needs to stop from the
// measured speed under its acceleration limit. The transition stores the executed action.

#include <span>

#include "pursuit/robots/mobile/mobile_config.hpp"

namespace pursuit::sim {

struct VetoedAction {
  double T = 0, R = 0;  // m/s, rad/s: what the drive executes
  bool vetoed = false;
};

// `ir`: beam ranges (beam k at k * 360 / beams degrees from the heading, counter-clockwise);
// `measured_t`: the encoders' translational velocity, m/s.
VetoedAction ApplyVeto(double T, double R, std::span<const double> ir, double measured_t,
                       const IrRingConfig& ring, const MobileDriveConfig& drive);

}  // namespace pursuit::sim
