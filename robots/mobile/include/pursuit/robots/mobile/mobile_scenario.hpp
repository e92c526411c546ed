#pragma once
// Mobile scenarios (mobile/wander, mobile/servo, mobile/forage) from YAML: the one place where a
// scenario mapping becomes sim::MobileScenarioConfig. Every key mirrors a field of
// mobile_config.hpp, where the defaults and units are documented:
//
//   control_hz  physics_substeps  episode_s  trace_smoothing  goal_row_frac  goal_tolerance_px
//   goal_hold_steps  target_margin_px  target_px: [u, v]
//   drive:  {radius_m, mass_kg, max_translation_mps, max_rotation_radps, max_translation_accel,
//            max_rotation_accel, drive_force_n, drive_torque_nm}
//   camera: {width, height, hfov_deg, height_m, forward_m, pitch_deg, yaw_offset_deg,
//            roll_offset_deg, noise_std}
//   ir:     {beams, range_m, height_m, veto_distance_m, veto_rotation_radps}
//   layout: {seed, width_m, depth_m, partitions, wall_height_m, wall_thickness_m, pillars,
//            ir_invisible_pillars, pillar_radius_m, plant_pot, objects, object_radius_m,
//            object_height_m, light_min, light_max, light_period_m, carpet_bgr, carpet_texture,
//            wall_bgr, pillar_bgr, pot_bgr, object_bgr}
//   reward: {carpet, forward, smooth, position, energy, servo_smooth, lost}

#include <string>
#include <vector>

#include "pursuit/core/config_node.hpp"
#include "pursuit/robots/mobile/mobile_config.hpp"

namespace pursuit::robots::mobile {

std::vector<std::string> KnownMobileScenarios();
// Defaults of a known scenario; throws core::UsageError listing the known ones otherwise.
sim::MobileScenarioConfig DefaultMobileScenario(const std::string& name);
void ApplyMobileScenario(const core::ConfigNode& node, sim::MobileScenarioConfig& config);
sim::MobileScenarioConfig BuildMobileScenario(const std::string& name,
                                              const std::string& overrides_yaml,
                                              const std::string& origin);

}  // namespace pursuit::robots::mobile
