#pragma once
// Seed 000's tracking metrics for one head episode, from what perception reported and what the
// simulator knew: target position and velocity bias/spread in pixels, pursuit lag by
// cross-correlation of target bearing and camera angle, and, for targets that jump (static
// scenarios), settle time and overshoot after each jump.

#include <cstdint>
#include <span>
#include <vector>

#include "pursuit/eval/lag.hpp"

namespace pursuit::eval {

// One entry per control step, all vectors the same length.
struct HeadTrace {
  double dt = 1.0 / 15.0;
  std::vector<double> x_px;            // perception: error to desired position
  std::vector<double> dx_pxps;         // perception: pixel velocity
  std::vector<uint8_t> visible;        // perception: target found
  std::vector<double> joint_angle;     // rad
  std::vector<double> joint_velocity;  // rad/s (last command)
  std::vector<double> action;          // commanded velocity, rad/s
  std::vector<double> target_bearing;  // ground truth, rad
  std::vector<double> true_x_px;       // ground truth pixel error
  std::vector<uint8_t> in_view;        // ground truth
};

struct HeadMetricOptions {
  double max_lag_s = 1.0;            // cross-correlation search range
  double settle_band_px = 4.0;       // settled when |x| stays within this band...
  int settle_hold_steps = 3;         // ...for this many steps
  double track_tolerance_px = 10.0;  // perception must agree with ground truth within this
  double jump_threshold_rad = 0.15;  // a target bearing change per step above this is a jump
                                     // (a swing at default amplitudes moves < 0.08 rad/step)
};

struct HeadMetrics {
  bool success = false;  // the target stayed in view and tracked on every step
  int steps = 0;
  double position_bias_px = 0.0;   // mean of x over visible steps
  double position_std_px = 0.0;    // standard deviation of x
  double velocity_bias_pxps = 0.0; // mean of dx
  double velocity_std_pxps = 0.0;
  double lag_s = 0.0;         // camera angle behind target bearing, >= 0; NaN if no motion
  double settle_s = 0.0;      // mean settle time over jumps; NaN when the target never jumps
  double overshoot_px = 0.0;  // mean overshoot past zero after jumps; NaN without jumps
};

HeadMetrics ComputeHeadMetrics(const HeadTrace& trace, const HeadMetricOptions& options = {});

}  // namespace pursuit::eval
