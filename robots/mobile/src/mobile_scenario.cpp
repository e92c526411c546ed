#include "pursuit/robots/mobile/mobile_scenario.hpp"

#include "pursuit/core/errors.hpp"

namespace pursuit::robots::mobile {

namespace {

void ApplyDrive(const core::ConfigNode& n, sim::MobileDriveConfig& d) {
  n.RejectUnknownKeys({"radius_m", "mass_kg", "max_translation_mps", "max_rotation_radps",
                       "max_translation_accel", "max_rotation_accel", "drive_force_n",
                       "drive_torque_nm"});
  d.radius_m = n.GetDouble("radius_m", d.radius_m, 0.05, 1.0);
  d.mass_kg = n.GetDouble("mass_kg", d.mass_kg, 1.0, 500.0);
  d.max_translation_mps = n.GetDouble("max_translation_mps", d.max_translation_mps, 0.01, 3.0);
  d.max_rotation_radps = n.GetDouble("max_rotation_radps", d.max_rotation_radps, 0.01, 6.0);
  d.max_translation_accel =
      n.GetDouble("max_translation_accel", d.max_translation_accel, 0.01, 20.0);
  d.max_rotation_accel = n.GetDouble("max_rotation_accel", d.max_rotation_accel, 0.01, 50.0);
  d.drive_force_n = n.GetDouble("drive_force_n", d.drive_force_n, 1.0, 1e5);
  d.drive_torque_nm = n.GetDouble("drive_torque_nm", d.drive_torque_nm, 0.1, 1e5);
}

void ApplyCamera(const core::ConfigNode& n, sim::MobileCameraConfig& c) {
  n.RejectUnknownKeys({"width", "height", "hfov_deg", "height_m", "forward_m", "pitch_deg",
                       "yaw_offset_deg", "roll_offset_deg", "noise_std"});
  c.width = n.GetInt("width", c.width, 56, 1024);
  c.height = n.GetInt("height", c.height, 40, 1024);
  c.hfov_deg = n.GetDouble("hfov_deg", c.hfov_deg, 10.0, 150.0);
  c.height_m = n.GetDouble("height_m", c.height_m, 0.1, 3.0);
  c.forward_m = n.GetDouble("forward_m", c.forward_m, -1.0, 1.0);
  c.pitch_deg = n.GetDouble("pitch_deg", c.pitch_deg, 1.0, 89.0);
  c.yaw_offset_deg = n.GetDouble("yaw_offset_deg", c.yaw_offset_deg, -45.0, 45.0);
  c.roll_offset_deg = n.GetDouble("roll_offset_deg", c.roll_offset_deg, -45.0, 45.0);
  c.noise_std = n.GetDouble("noise_std", c.noise_std, 0.0, 50.0);
}

void ApplyIr(const core::ConfigNode& n, sim::IrRingConfig& r) {
  n.RejectUnknownKeys({"beams", "range_m", "height_m", "veto_distance_m", "veto_rotation_radps"});
  r.beams = n.GetInt("beams", r.beams, 4, 360);
  r.range_m = n.GetDouble("range_m", r.range_m, 0.01, 5.0);
  r.height_m = n.GetDouble("height_m", r.height_m, 0.0, 2.0);
  r.veto_distance_m = n.GetDouble("veto_distance_m", r.veto_distance_m, 0.0, 2.0);
  r.veto_rotation_radps = n.GetDouble("veto_rotation_radps", r.veto_rotation_radps, 0.0, 6.0);
}

std::vector<double> GetBgr(const core::ConfigNode& n, const std::string& key,
                           const std::vector<double>& fallback) {
  std::vector<double> v = n.GetDoubleList(key, fallback);
  bool ok = v.size() == 3;
  for (double x : v) ok = ok && x >= 0.0 && x <= 255.0;
  if (!ok) {
    n.Problems().Add(n.Where(key) + ": must be [B, G, R], each in [0, 255]");
    return fallback;
  }
  return v;
}

void ApplyLayout(const core::ConfigNode& n, sim::OfficeLayoutConfig& l) {
  n.RejectUnknownKeys({"seed", "width_m", "depth_m", "partitions", "wall_height_m",
                       "wall_thickness_m", "pillars", "ir_invisible_pillars", "pillar_radius_m",
                       "plant_pot", "objects", "object_radius_m", "object_height_m", "light_min",
                       "light_max", "light_period_m", "carpet_bgr", "carpet_texture", "wall_bgr",
                       "pillar_bgr", "pot_bgr", "object_bgr"});
  l.seed = static_cast<unsigned long>(n.GetInt("seed", static_cast<int>(l.seed), 0, 1 << 30));
  l.width_m = n.GetDouble("width_m", l.width_m, 3.0, 100.0);
  l.depth_m = n.GetDouble("depth_m", l.depth_m, 3.0, 100.0);
  l.partitions = n.GetInt("partitions", l.partitions, 0, 20);
  l.wall_height_m = n.GetDouble("wall_height_m", l.wall_height_m, 0.3, 5.0);
  l.wall_thickness_m = n.GetDouble("wall_thickness_m", l.wall_thickness_m, 0.02, 1.0);
  l.pillars = n.GetInt("pillars", l.pillars, 0, 100);
  l.ir_invisible_pillars = n.GetInt("ir_invisible_pillars", l.ir_invisible_pillars, 0, 100);
  l.pillar_radius_m = n.GetDouble("pillar_radius_m", l.pillar_radius_m, 0.03, 1.0);
  l.plant_pot = n.GetBool("plant_pot", l.plant_pot);
  l.objects = n.GetInt("objects", l.objects, 0, 100);
  l.object_radius_m = n.GetDouble("object_radius_m", l.object_radius_m, 0.01, 0.5);
  l.object_height_m = n.GetDouble("object_height_m", l.object_height_m, 0.005, 0.5);
  l.light_min = n.GetDouble("light_min", l.light_min, 0.1, 2.0);
  l.light_max = n.GetDouble("light_max", l.light_max, 0.1, 2.0);
  l.light_period_m = n.GetDouble("light_period_m", l.light_period_m, 0.1, 1000.0);
  l.carpet_bgr = GetBgr(n, "carpet_bgr", l.carpet_bgr);
  l.carpet_texture = n.GetDouble("carpet_texture", l.carpet_texture, 0.0, 100.0);
  l.wall_bgr = GetBgr(n, "wall_bgr", l.wall_bgr);
  l.pillar_bgr = GetBgr(n, "pillar_bgr", l.pillar_bgr);
  l.pot_bgr = GetBgr(n, "pot_bgr", l.pot_bgr);
  l.object_bgr = GetBgr(n, "object_bgr", l.object_bgr);
  if (l.light_min > l.light_max) {
    n.Problems().Add(n.Where("light_min") + ": must not exceed light_max");
  }
}

void ApplyReward(const core::ConfigNode& n, sim::MobileRewardWeights& r) {
  n.RejectUnknownKeys({"carpet", "forward", "smooth", "position", "energy", "servo_smooth",
                       "lost"});
  r.carpet = n.GetDouble("carpet", r.carpet, 0.0, 1000.0);
  r.forward = n.GetDouble("forward", r.forward, 0.0, 1000.0);
  r.smooth = n.GetDouble("smooth", r.smooth, 0.0, 1000.0);
  r.position = n.GetDouble("position", r.position, 0.0, 1000.0);
  r.energy = n.GetDouble("energy", r.energy, 0.0, 1000.0);
  r.servo_smooth = n.GetDouble("servo_smooth", r.servo_smooth, 0.0, 1000.0);
  r.lost = n.GetDouble("lost", r.lost, 0.0, 1e6);
}

}  // namespace

std::vector<std::string> KnownMobileScenarios() {
  return {"mobile/wander", "mobile/servo", "mobile/forage"};
}

sim::MobileScenarioConfig DefaultMobileScenario(const std::string& name) {
  sim::MobileScenarioConfig c;
  c.name = name;
  if (name == "mobile/wander") {
    c.task = sim::MobileTask::kWander;
    c.episode_s = 60.0;
  } else if (name == "mobile/servo") {
    c.task = sim::MobileTask::kServo;
    c.episode_s = 12.0;
  } else if (name == "mobile/forage") {
    c.task = sim::MobileTask::kForage;
    c.episode_s = 120.0;
  } else {
    throw core::UsageError("unknown mobile scenario '" + name +
                           "' (known: " + core::JoinNames(KnownMobileScenarios()) + ")");
  }
  return c;
}

void ApplyMobileScenario(const core::ConfigNode& n, sim::MobileScenarioConfig& c) {
  n.RejectUnknownKeys({"control_hz", "physics_substeps", "episode_s", "trace_smoothing",
                       "goal_row_frac", "goal_tolerance_px", "goal_hold_steps",
                       "target_margin_px", "target_px", "drive", "camera", "ir", "layout",
                       "reward"});
  c.control_hz = n.GetDouble("control_hz", c.control_hz, 1.0, 100.0);
  c.physics_substeps = n.GetInt("physics_substeps", c.physics_substeps, 1, 100);
  c.episode_s = n.GetDouble("episode_s", c.episode_s, 0.1, 36000.0);
  c.trace_smoothing = n.GetDouble("trace_smoothing", c.trace_smoothing, 0.0, 0.999);
  c.goal_row_frac = n.GetDouble("goal_row_frac", c.goal_row_frac, 0.05, 0.95);
  c.goal_tolerance_px = n.GetDouble("goal_tolerance_px", c.goal_tolerance_px, 0.5, 100.0);
  c.goal_hold_steps = n.GetInt("goal_hold_steps", c.goal_hold_steps, 1, 1000);
  c.target_margin_px = n.GetDouble("target_margin_px", c.target_margin_px, 0.0, 100.0);
  c.target_px = n.GetDoubleList("target_px", c.target_px);
  ApplyDrive(n.Child("drive"), c.drive);
  ApplyCamera(n.Child("camera"), c.camera);
  ApplyIr(n.Child("ir"), c.ir);
  ApplyLayout(n.Child("layout"), c.layout);
  ApplyReward(n.Child("reward"), c.reward);
}

sim::MobileScenarioConfig BuildMobileScenario(const std::string& name,
                                              const std::string& overrides_yaml,
                                              const std::string& origin) {
  sim::MobileScenarioConfig config = DefaultMobileScenario(name);
  const auto node = core::ConfigNode::LoadString(overrides_yaml, origin);
  ApplyMobileScenario(node, config);
  node.Problems().ThrowIfAny();
  return config;
}

}  // namespace pursuit::robots::mobile
