#pragma once
// Head scenarios (head/swing, head/static) from YAML: the one place where a scenario mapping
// becomes sim::HeadScenarioConfig. Every key mirrors a field of sim/head_config.hpp, where the
// defaults and units are documented:
//
//   control_hz: 15            physics_substeps: 10     episode_s: 32
//   action_delay_steps: 0     target_radius_m: 0.05
//   camera:   {width, height, hfov_deg, noise_std}
//   joint:    {max_velocity, max_acceleration, lower_limit, upper_limit, slow_zone, max_torque}
//   pendulum: {length_m, distance_m, anchor_x_m, anchor_y_m, amplitude_min_deg,
//              amplitude_max_deg, linear_damping}
//   hand:     {distance_m, bearings_deg, shuffle, hold_s, height_m}
//   board:    {distance_m, texture_contrast, target_bearings_deg}
//   reward:   {smooth_joint, position, target_velocity}

#include <string>

#include "pursuit/core/config_node.hpp"
#include "pursuit/robots/head/head_controllers.hpp"
#include "pursuit/robots/head/head_config.hpp"

namespace pursuit::robots::head {

// Applies a scenario mapping onto `config`, recording problems in the node's problem list.
void ApplyHeadScenario(const core::ConfigNode& node, sim::HeadScenarioConfig& config);

// Scenario defaults for `name` with `overrides_yaml` applied; throws core::ConfigError naming
// `origin`, the key and the accepted values.
sim::HeadScenarioConfig BuildHeadScenario(const std::string& name,
                                          const std::string& overrides_yaml,
                                          const std::string& origin);

// Calibration of the hand-coded head controllers for a scenario's camera, joint and rate.
learn::HeadControllerConfig HeadCalibration(const sim::HeadScenarioConfig& scenario);

}  // namespace pursuit::robots::head
