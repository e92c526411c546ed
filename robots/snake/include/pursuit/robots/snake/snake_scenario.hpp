#pragma once
// Snake scenarios (snake/train, snake/eval) from YAML: the one place where a scenario mapping
// becomes sim::SnakeScenarioConfig. Every key mirrors a field of snake_config.hpp, where the
// defaults and units are documented; a track is a list of segments, so a new track needs no code:
//
//   mode: direct            # direct | indirect | indirect-plus
//   robot: {servo_gain: 20, friction_across: 1.0, ...}
//   gait: {amplitude_deg: 60, phase_shift_deg: 60, omega_rad_s: 9.27, ...}
//   camera: {hfov_deg: 90, far_clip_m: 15, ...}
//   episode: {max_steps: 1024, failure_distance_m: 15}
//   track:
//     pace_m_per_step: 0.08
//     finish_below_x_m: -8       # optional
//     segments:                  # replaces the scenario's segments when given
//       - {kind: straight, length_m: 8}
//       - {kind: turn, angle_deg: -90, radius_m: 0}
//       - {kind: circle, radius_m: 40, clockwise: true}
//       - {kind: random-periods, lateral_m_per_step: 0.05, period_min_steps: 30,
//          period_max_steps: 210}

#include <string>
#include <vector>

#include "pursuit/core/config_node.hpp"
#include "pursuit/robots/snake/snake_config.hpp"

namespace pursuit::robots::snake {

// Applies a scenario mapping onto `config`, recording problems in the node's problem list.
void ApplySnakeScenario(const core::ConfigNode& node, sim::SnakeScenarioConfig& config);

// Scenario defaults for `name` with `overrides_yaml` applied; throws core::ConfigError naming
// `origin`, the key and the accepted values.
sim::SnakeScenarioConfig BuildSnakeScenario(const std::string& name,
                                            const std::string& overrides_yaml,
                                            const std::string& origin);

// "direct", "indirect", "indirect-plus".
std::string SnakeModeName(sim::SnakeControlMode mode);

}  // namespace pursuit::robots::snake

namespace pursuit::robots::snake {

// The range of each action value the scenario's control mode accepts (the env clips to it):
// direct 8 joint targets within +-joint_limit; indirect the bias b in [-max_bias, max_bias];
// indirect-plus b and the frequency and amplitude scales as offsets from 1 (0 = Table 3.1's
// gait, see SnakeEnv), so that a policy's initial mean action of 0 is the nominal gait.
struct ActionBounds {
  std::vector<double> low;
  std::vector<double> high;
};
ActionBounds SnakeActionBounds(const sim::SnakeScenarioConfig& scenario);

}  // namespace pursuit::robots::snake
