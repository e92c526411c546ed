#include "pursuit/robots/head/head_scenario.hpp"

#include <cmath>
#include <numbers>

namespace pursuit::robots::head {

namespace {

void ApplyCamera(const core::ConfigNode& n, sim::HeadCameraConfig& c) {
  n.RejectUnknownKeys({"width", "height", "hfov_deg", "noise_std"});
  c.width = n.GetInt("width", c.width, 16, 1024);
  c.height = n.GetInt("height", c.height, 16, 1024);
  c.hfov_deg = n.GetDouble("hfov_deg", c.hfov_deg, 5.0, 150.0);
  c.noise_std = n.GetDouble("noise_std", c.noise_std, 0.0, 100.0);
}

void ApplyJoint(const core::ConfigNode& n, sim::HeadJointConfig& j) {
  n.RejectUnknownKeys({"max_velocity", "max_acceleration", "lower_limit", "upper_limit",
                       "slow_zone", "max_torque"});
  j.max_velocity = n.GetDouble("max_velocity", j.max_velocity, 0.01, 20.0);
  j.max_acceleration = n.GetDouble("max_acceleration", j.max_acceleration, 0.01, 1000.0);
  j.lower_limit = n.GetDouble("lower_limit", j.lower_limit, -3.0, 0.0);
  j.upper_limit = n.GetDouble("upper_limit", j.upper_limit, 0.0, 3.0);
  j.slow_zone = n.GetDouble("slow_zone", j.slow_zone, 0.0, 1.0);
  j.max_torque = n.GetDouble("max_torque", j.max_torque, 0.01, 1000.0);
}

void ApplyPendulum(const core::ConfigNode& n, sim::PendulumConfig& p) {
  n.RejectUnknownKeys({"length_m", "distance_m", "anchor_x_m", "anchor_y_m", "amplitude_min_deg",
                       "amplitude_max_deg", "linear_damping"});
  p.length_m = n.GetDouble("length_m", p.length_m, 0.05, 20.0);
  p.distance_m = n.GetDouble("distance_m", p.distance_m, 0.1, 20.0);
  p.anchor_x_m = n.GetDouble("anchor_x_m", p.anchor_x_m, -10.0, 10.0);
  p.anchor_y_m = n.GetDouble("anchor_y_m", p.anchor_y_m, -20.0, 20.0);
  p.amplitude_min_deg = n.GetDouble("amplitude_min_deg", p.amplitude_min_deg, 0.0, 80.0);
  p.amplitude_max_deg = n.GetDouble("amplitude_max_deg", p.amplitude_max_deg, 0.0, 80.0);
  p.linear_damping = n.GetDouble("linear_damping", p.linear_damping, 0.0, 1.0);
  if (p.amplitude_min_deg > p.amplitude_max_deg) {
    n.Problems().Add(n.Where("amplitude_min_deg") + ": must not exceed amplitude_max_deg");
  }
}

void ApplyHand(const core::ConfigNode& n, sim::HandTargetConfig& h) {
  n.RejectUnknownKeys({"distance_m", "bearings_deg", "shuffle", "hold_s", "height_m"});
  h.distance_m = n.GetDouble("distance_m", h.distance_m, 0.1, 20.0);
  h.bearings_deg = n.GetDoubleList("bearings_deg", h.bearings_deg);
  if (h.bearings_deg.empty()) n.Problems().Add(n.Where("bearings_deg") + ": needs a bearing");
  h.shuffle = n.GetBool("shuffle", h.shuffle);
  h.hold_s = n.GetDouble("hold_s", h.hold_s, 0.1, 600.0);
  h.height_m = n.GetDouble("height_m", h.height_m, -5.0, 5.0);
}

void ApplyBoard(const core::ConfigNode& n, sim::BoardConfig& b) {
  n.RejectUnknownKeys({"distance_m", "texture_contrast", "target_bearings_deg"});
  b.distance_m = n.GetDouble("distance_m", b.distance_m, 0.2, 50.0);
  b.texture_contrast = n.GetDouble("texture_contrast", b.texture_contrast, 0.0, 127.0);
  b.target_bearings_deg = n.GetDoubleList("target_bearings_deg", b.target_bearings_deg);
}

void ApplyReward(const core::ConfigNode& n, sim::HeadRewardWeights& r) {
  n.RejectUnknownKeys({"smooth_joint", "position", "target_velocity"});
  r.smooth_joint = n.GetDouble("smooth_joint", r.smooth_joint, 0.0, 1000.0);
  r.position = n.GetDouble("position", r.position, 0.0, 1000.0);
  r.target_velocity = n.GetDouble("target_velocity", r.target_velocity, 0.0, 1000.0);
}

}  // namespace

void ApplyHeadScenario(const core::ConfigNode& n, sim::HeadScenarioConfig& c) {
  n.RejectUnknownKeys({"control_hz", "physics_substeps", "episode_s", "action_delay_steps",
                       "target_radius_m", "camera", "joint", "pendulum", "hand", "board",
                       "reward"});
  c.action_delay_steps = n.GetInt("action_delay_steps", c.action_delay_steps, 0, 100);
  c.control_hz = n.GetDouble("control_hz", c.control_hz, 1.0, 1000.0);
  c.physics_substeps = n.GetInt("physics_substeps", c.physics_substeps, 1, 100);
  c.episode_s = n.GetDouble("episode_s", c.episode_s, 0.1, 3600.0);
  c.target_radius_m = n.GetDouble("target_radius_m", c.target_radius_m, 0.001, 1.0);
  ApplyCamera(n.Child("camera"), c.camera);
  ApplyJoint(n.Child("joint"), c.joint);
  ApplyPendulum(n.Child("pendulum"), c.pendulum);
  ApplyHand(n.Child("hand"), c.hand);
  ApplyBoard(n.Child("board"), c.board);
  ApplyReward(n.Child("reward"), c.reward);
}

sim::HeadScenarioConfig BuildHeadScenario(const std::string& name,
                                          const std::string& overrides_yaml,
                                          const std::string& origin) {
  sim::HeadScenarioConfig config = sim::DefaultHeadScenario(name);
  const auto node = core::ConfigNode::LoadString(overrides_yaml, origin);
  ApplyHeadScenario(node, config);
  node.Problems().ThrowIfAny();
  return config;
}

learn::HeadControllerConfig HeadCalibration(const sim::HeadScenarioConfig& scenario) {
  learn::HeadControllerConfig head;
  const double half_fov = scenario.camera.hfov_deg * std::numbers::pi / 360.0;
  head.focal_px = (scenario.camera.width / 2.0) / std::tan(half_fov);
  head.control_period_s = 1.0 / scenario.control_hz;
  head.max_velocity = scenario.joint.max_velocity;
  return head;
}

}  // namespace pursuit::robots::head
