#pragma once
// The slithering gait of seed 002 eqs. 3.1-3.3 (snake_config.hpp, SlitheringGaitConfig, states
// the equations with the corrections of seeds/README.md and the bias reading). SnakeEnv runs it
// for the indirect control modes; hand-coded steering baselines can run it too.

#include <span>
#include <vector>

#include "pursuit/robots/snake/snake_config.hpp"

namespace pursuit::sim {

// What the agent (or a baseline) sets each control step.
struct GaitCommand {
  double bias = 0.0;             // b, the turning "radius" (see the bias reading)
  double frequency_scale = 1.0;  // multiplies omega
  double amplitude_scale = 1.0;  // multiplies every A_i
};

// Eq. 3.1 (corrected): A_i = a * (i * y / K + z), without the amplitude scale.
double GaitAmplitude(const SlitheringGaitConfig& config, int joint, int joints);
// The per-joint offset of bias b (odd, 0 at b = 0, largest at |b| = bias_min_radius_m).
double GaitBiasOffset(const SlitheringGaitConfig& config, double bias);

// Eqs. 3.1-3.3 and the head correction at time t (s) and wave phase `phase` (rad; omega * t for a
// constant frequency), for `out.size()` joints. Not clipped to the joint limits.
void GaitAngles(const SlitheringGaitConfig& config, double t, double phase,
                const GaitCommand& command, std::span<double> out);

// The gait's clock: integrates the phase so that a changing frequency scale never jumps it.
class SlitheringGait {
 public:
  SlitheringGait(SlitheringGaitConfig config, int joints);
  void Reset();
  // Advances the clock by dt and writes the joint targets for the new time into `out`.
  void Advance(double dt, const GaitCommand& command, std::span<double> out);
  double Time() const { return time_s_; }
  double Phase() const { return phase_; }
  const SlitheringGaitConfig& Config() const { return config_; }

 private:
  SlitheringGaitConfig config_;
  int joints_;
  double time_s_ = 0.0;
  double phase_ = 0.0;
};

}  // namespace pursuit::sim
