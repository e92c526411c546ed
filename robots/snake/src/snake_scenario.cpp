#include "pursuit/robots/snake/snake_scenario.hpp"

#include "pursuit/core/errors.hpp"

namespace pursuit::robots::snake {

namespace {

void ApplyRobot(const core::ConfigNode& n, sim::SnakeRobotConfig& r) {
  n.RejectUnknownKeys({"link_mass_kg", "joint_limit_deg", "servo_gain", "servo_max_velocity",
                       "servo_max_force", "friction_along", "friction_across",
                       "quickstep_iterations"});
  r.link_mass_kg = n.GetDouble("link_mass_kg", r.link_mass_kg, 0.01, 100.0);
  r.joint_limit_rad = n.GetDouble("joint_limit_deg", r.joint_limit_rad / sim::kSnakeDegToRad,
                                  1.0, 90.0) *
                      sim::kSnakeDegToRad;
  r.servo_gain = n.GetDouble("servo_gain", r.servo_gain, 0.1, 1000.0);
  r.servo_max_velocity = n.GetDouble("servo_max_velocity", r.servo_max_velocity, 0.1, 100.0);
  r.servo_max_force = n.GetDouble("servo_max_force", r.servo_max_force, 0.01, 10000.0);
  r.friction_along = n.GetDouble("friction_along", r.friction_along, 0.0, 10.0);
  r.friction_across = n.GetDouble("friction_across", r.friction_across, 0.0, 10.0);
  r.quickstep_iterations = n.GetInt("quickstep_iterations", r.quickstep_iterations, 1, 1000);
}

void ApplyGait(const core::ConfigNode& n, sim::SlitheringGaitConfig& g) {
  n.RejectUnknownKeys({"amplitude_deg", "phase_shift_deg", "omega_rad_s", "reduction_y",
                       "reduction_z", "smoothness_p", "bias_min_radius_m", "max_bias",
                       "head_correction", "min_frequency_scale", "max_frequency_scale",
                       "min_amplitude_scale", "max_amplitude_scale", "scale_action_gain"});
  constexpr double kDeg = sim::kSnakeDegToRad;
  g.amplitude_rad = n.GetDouble("amplitude_deg", g.amplitude_rad / kDeg, 0.0, 90.0) * kDeg;
  g.phase_shift_rad = n.GetDouble("phase_shift_deg", g.phase_shift_rad / kDeg, -180.0, 180.0) *
                      kDeg;
  g.omega_rad_s = n.GetDouble("omega_rad_s", g.omega_rad_s, 0.0, 100.0);
  g.reduction_y = n.GetDouble("reduction_y", g.reduction_y, -10.0, 10.0);
  g.reduction_z = n.GetDouble("reduction_z", g.reduction_z, -10.0, 10.0);
  g.smoothness_p = n.GetDouble("smoothness_p", g.smoothness_p, -100.0, 0.0);
  g.bias_min_radius_m = n.GetDouble("bias_min_radius_m", g.bias_min_radius_m, 0.01, 100.0);
  g.max_bias = n.GetDouble("max_bias", g.max_bias, 0.01, 1000.0);
  const std::string head = n.GetChoice("head_correction", "body-mean-heading",
                                       {"none", "joint-mean", "body-mean-heading"});
  g.head_correction = head == "none"         ? sim::SnakeHeadCorrection::kNone
                      : head == "joint-mean" ? sim::SnakeHeadCorrection::kJointMean
                                             : sim::SnakeHeadCorrection::kBodyMeanHeading;
  g.min_frequency_scale = n.GetDouble("min_frequency_scale", g.min_frequency_scale, 0.0, 10.0);
  g.max_frequency_scale = n.GetDouble("max_frequency_scale", g.max_frequency_scale, 0.0, 10.0);
  g.min_amplitude_scale = n.GetDouble("min_amplitude_scale", g.min_amplitude_scale, 0.0, 10.0);
  g.max_amplitude_scale = n.GetDouble("max_amplitude_scale", g.max_amplitude_scale, 0.0, 10.0);
  g.scale_action_gain = n.GetDouble("scale_action_gain", g.scale_action_gain, 1e-3, 10.0);
  if (g.min_frequency_scale > g.max_frequency_scale) {
    n.Problems().Add(n.Where("min_frequency_scale") + ": must not exceed max_frequency_scale");
  }
  if (g.min_amplitude_scale > g.max_amplitude_scale) {
    n.Problems().Add(n.Where("min_amplitude_scale") + ": must not exceed max_amplitude_scale");
  }
}

void ApplyCamera(const core::ConfigNode& n, sim::SnakeCameraConfig& c) {
  n.RejectUnknownKeys({"hfov_deg", "far_clip_m", "pitch_deg"});
  c.hfov_deg = n.GetDouble("hfov_deg", c.hfov_deg, 5.0, 170.0);
  c.far_clip_m = n.GetDouble("far_clip_m", c.far_clip_m, 0.5, 1000.0);
  c.pitch_deg = n.GetDouble("pitch_deg", c.pitch_deg, -45.0, 45.0);
}

void ApplySegment(const core::ConfigNode& n, sim::TrackSegment& s) {
  n.RejectUnknownKeys({"kind", "length_m", "angle_deg", "radius_m", "clockwise",
                       "lateral_m_per_step", "period_min_steps", "period_max_steps"});
  const std::string kind =
      n.GetChoice("kind", "straight", {"straight", "turn", "circle", "random-periods"});
  s.kind = kind == "turn"             ? sim::TrackSegment::kTurn
           : kind == "circle"         ? sim::TrackSegment::kCircle
           : kind == "random-periods" ? sim::TrackSegment::kRandomPeriods
                                      : sim::TrackSegment::kStraight;
  if (!n.Has("kind")) n.Problems().Add(n.Where("kind") + ": required (straight, turn, circle, "
                                                         "random-periods)");
  s.length_m = n.GetDouble("length_m", s.length_m, 0.0, 1e6);
  s.angle_deg = n.GetDouble("angle_deg", s.angle_deg, -3600.0, 3600.0);
  s.radius_m = n.GetDouble("radius_m", s.radius_m, 0.0, 1e6);
  s.clockwise = n.GetBool("clockwise", s.clockwise);
  s.lateral_m_per_step = n.GetDouble("lateral_m_per_step", s.lateral_m_per_step, 0.0, 10.0);
  s.period_min_steps = n.GetInt("period_min_steps", s.period_min_steps, 1, 1000000);
  s.period_max_steps = n.GetInt("period_max_steps", s.period_max_steps, 1, 1000000);
  if (s.period_min_steps > s.period_max_steps) {
    n.Problems().Add(n.Where("period_min_steps") + ": must not exceed period_max_steps");
  }
  if (s.kind == sim::TrackSegment::kCircle && s.radius_m <= 0.0) {
    n.Problems().Add(n.Where("radius_m") + ": a circle needs a radius above 0");
  }
}

void ApplyTrack(const core::ConfigNode& n, sim::TrackConfig& t) {
  n.RejectUnknownKeys({"name", "start_x_m", "start_y_m", "start_heading_deg", "pace_m_per_step",
                       "lead_m", "finish_below_x_m", "segments"});
  t.name = n.GetString("name", t.name);
  t.start_x_m = n.GetDouble("start_x_m", t.start_x_m, -1e4, 1e4);
  t.start_y_m = n.GetDouble("start_y_m", t.start_y_m, -1e4, 1e4);
  t.start_heading_deg = n.GetDouble("start_heading_deg", t.start_heading_deg, -360.0, 360.0);
  t.pace_m_per_step = n.GetDouble("pace_m_per_step", t.pace_m_per_step, 0.0, 10.0);
  t.lead_m = n.GetDouble("lead_m", t.lead_m, -1e3, 1e3);
  if (n.Has("finish_below_x_m")) {
    if (n.Raw()["finish_below_x_m"].IsNull()) {
      t.finish_below_x_m.reset();
    } else {
      t.finish_below_x_m = n.GetDouble("finish_below_x_m", 0.0, -1e6, 1e6);
    }
  }
  if (n.Has("segments")) {
    t.segments.clear();
    for (const auto& s : n.ChildList("segments")) {
      sim::TrackSegment segment;
      ApplySegment(s, segment);
      t.segments.push_back(segment);
    }
  }
}

}  // namespace

std::string SnakeModeName(sim::SnakeControlMode mode) {
  switch (mode) {
    case sim::SnakeControlMode::kDirect:
      return "direct";
    case sim::SnakeControlMode::kIndirectPlus:
      return "indirect-plus";
    case sim::SnakeControlMode::kIndirect:
      break;
  }
  return "indirect";
}

void ApplySnakeScenario(const core::ConfigNode& n, sim::SnakeScenarioConfig& c) {
  n.RejectUnknownKeys({"mode", "robot", "gait", "camera", "target", "episode", "track"});
  const std::string mode =
      n.GetChoice("mode", SnakeModeName(c.mode), {"direct", "indirect", "indirect-plus"});
  c.mode = mode == "direct"          ? sim::SnakeControlMode::kDirect
           : mode == "indirect-plus" ? sim::SnakeControlMode::kIndirectPlus
                                     : sim::SnakeControlMode::kIndirect;
  ApplyRobot(n.Child("robot"), c.robot);
  ApplyGait(n.Child("gait"), c.gait);
  ApplyCamera(n.Child("camera"), c.camera);
  const auto target = n.Child("target");
  target.RejectUnknownKeys({"radius_m"});
  c.target.radius_m = target.GetDouble("radius_m", c.target.radius_m, 0.01, 10.0);
  const auto episode = n.Child("episode");
  episode.RejectUnknownKeys({"max_steps", "failure_distance_m"});
  c.episode.max_steps = episode.GetInt("max_steps", c.episode.max_steps, 1, 10000000);
  c.episode.failure_distance_m =
      episode.GetDouble("failure_distance_m", c.episode.failure_distance_m, 0.1, 1e4);
  ApplyTrack(n.Child("track"), c.track);
}

sim::SnakeScenarioConfig BuildSnakeScenario(const std::string& name,
                                            const std::string& overrides_yaml,
                                            const std::string& origin) {
  sim::SnakeScenarioConfig config = sim::DefaultSnakeScenario(name);
  const auto node = core::ConfigNode::LoadString(overrides_yaml, origin);
  ApplySnakeScenario(node, config);
  node.Problems().ThrowIfAny();
  return config;
}

}  // namespace pursuit::robots::snake

namespace pursuit::robots::snake {

ActionBounds SnakeActionBounds(const sim::SnakeScenarioConfig& scenario) {
  const int size = sim::SnakeActionSize(scenario.mode, scenario.robot);
  const auto& g = scenario.gait;
  if (scenario.mode == sim::SnakeControlMode::kDirect) {
    const double limit = scenario.robot.joint_limit_rad;
    return {std::vector<double>(static_cast<size_t>(size), -limit),
            std::vector<double>(static_cast<size_t>(size), limit)};
  }
  ActionBounds bounds{{-g.max_bias}, {g.max_bias}};
  if (scenario.mode == sim::SnakeControlMode::kIndirectPlus) {
    const double k = g.scale_action_gain;
    bounds.low.push_back((g.min_frequency_scale - 1.0) / k);
    bounds.high.push_back((g.max_frequency_scale - 1.0) / k);
    bounds.low.push_back((g.min_amplitude_scale - 1.0) / k);
    bounds.high.push_back((g.max_amplitude_scale - 1.0) / k);
  }
  return bounds;
}

}  // namespace pursuit::robots::snake
