// SnakeEnv: glue between the physics (SnakeWorld), the gait (SlitheringGait), the target track
// (TargetTrack), the camera (SnakeCamera) and seed 002's reward and failure rules. The order of
// one control step is written in snake_env.hpp.
//
// Reset(seed): mt19937_64(seed) draws, in this order, the track's seed and the seed of ODE's
// QuickStep constraint shuffling (SnakeWorld), the only randomness of an episode.

#include "pursuit/robots/snake/snake_env.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pursuit/core/errors.hpp"
#include "pursuit/robots/snake/snake_gait.hpp"
#include "pursuit/robots/snake/snake_track.hpp"
#include "snake_camera.hpp"
#include "snake_world.hpp"

namespace pursuit::sim {

namespace {

void Check(std::vector<std::string>& problems, bool ok, const std::string& field,
           const std::string& requirement) {
  if (!ok) problems.push_back(field + ": must be " + requirement);
}

void Validate(const SnakeScenarioConfig& c) {
  std::vector<std::string> p;
  const SnakeRobotConfig& r = c.robot;
  Check(p, r.links >= 2 && r.links <= 64, "robot.links", "in [2, 64]");
  Check(p, r.link_length_m > 0.0, "robot.link_length_m", "> 0");
  Check(p, r.link_width_m > 0.0, "robot.link_width_m", "> 0");
  Check(p, r.link_height_m > 0.0, "robot.link_height_m", "> 0");
  Check(p, r.link_mass_kg > 0.0, "robot.link_mass_kg", "> 0");
  Check(p, r.joint_limit_rad > 0.0 && r.joint_limit_rad <= std::numbers::pi,
        "robot.joint_limit_rad", "in (0, pi]");
  Check(p, r.servo_gain > 0.0, "robot.servo_gain", "> 0");
  Check(p, r.servo_max_velocity > 0.0, "robot.servo_max_velocity", "> 0");
  Check(p, r.servo_max_force > 0.0, "robot.servo_max_force", "> 0");
  Check(p, r.friction_along >= 0.0, "robot.friction_along", ">= 0");
  Check(p, r.friction_across >= 0.0, "robot.friction_across", ">= 0");
  Check(p, r.physics_dt_s > 0.0, "robot.physics_dt_s", "> 0");
  Check(p, r.physics_substeps >= 1, "robot.physics_substeps", ">= 1");
  Check(p, r.quickstep_iterations >= 1, "robot.quickstep_iterations", ">= 1");
  const SlitheringGaitConfig& g = c.gait;
  Check(p, g.bias_min_radius_m > 0.0, "gait.bias_min_radius_m", "> 0");
  Check(p, g.max_bias > 0.0, "gait.max_bias", "> 0");
  Check(p, g.smoothness_p <= 0.0, "gait.smoothness_p", "<= 0");
  Check(p, g.min_frequency_scale <= g.max_frequency_scale, "gait.min_frequency_scale",
        "<= gait.max_frequency_scale");
  Check(p, g.min_frequency_scale >= 0.0, "gait.min_frequency_scale", ">= 0");
  Check(p, g.min_amplitude_scale <= g.max_amplitude_scale, "gait.min_amplitude_scale",
        "<= gait.max_amplitude_scale");
  Check(p, g.min_amplitude_scale >= 0.0, "gait.min_amplitude_scale", ">= 0");
  const SnakeCameraConfig& cam = c.camera;
  Check(p, cam.width > 0 && cam.width <= 1024, "camera.width", "in [1, 1024]");
  Check(p, cam.height > 0 && cam.height <= 1024, "camera.height", "in [1, 1024]");
  Check(p, cam.hfov_deg > 0.0 && cam.hfov_deg < 170.0, "camera.hfov_deg", "in (0, 170)");
  Check(p, cam.far_clip_m > 0.0, "camera.far_clip_m", "> 0");
  Check(p, c.target.radius_m > 0.0, "target.radius_m", "> 0");
  Check(p, c.episode.max_steps >= 1, "episode.max_steps", ">= 1");
  Check(p, c.episode.failure_distance_m > 0.0, "episode.failure_distance_m", "> 0");
  Check(p, c.track.pace_m_per_step >= 0.0, "track.pace_m_per_step", ">= 0");
  for (size_t k = 0; k < c.track.segments.size(); ++k) {
    const TrackSegment& s = c.track.segments[k];
    const std::string f = "track.segments[" + std::to_string(k) + "]";
    if (s.kind == TrackSegment::kStraight) Check(p, s.length_m >= 0.0, f + ".length_m", ">= 0");
    if (s.kind == TrackSegment::kTurn) Check(p, s.radius_m >= 0.0, f + ".radius_m", ">= 0");
    if (s.kind == TrackSegment::kCircle) {
      Check(p, s.radius_m > 0.0, f + ".radius_m", "> 0");
      Check(p, s.angle_deg >= 0.0, f + ".angle_deg", ">= 0 (0 = forever)");
    }
    if (s.kind == TrackSegment::kRandomPeriods) {
      Check(p, s.period_min_steps >= 1, f + ".period_min_steps", ">= 1");
      Check(p, s.period_min_steps <= s.period_max_steps, f + ".period_min_steps",
            "<= period_max_steps");
    }
  }
  if (!p.empty()) {
    for (auto& problem : p) problem = "snake scenario '" + c.name + "': " + problem;
    throw core::ConfigError(std::move(p));
  }
}

double Distance(const std::array<double, 2>& a, const TrackPoint& b) {
  return std::hypot(b.x - a[0], b.y - a[1]);
}

}  // namespace

struct SnakeEnv::Impl {
  explicit Impl(SnakeScenarioConfig c)
      : config((Validate(c), std::move(c))),
        joints(config.robot.links - 1),
        gait(config.gait, joints),
        camera(config.camera, config.target.radius_m),
        track(config.track, 0),
        targets(static_cast<size_t>(joints), 0.0) {}

  double Clip(double v) const {
    return std::clamp(v, -config.robot.joint_limit_rad, config.robot.joint_limit_rad);
  }

  void Observe() {
    reading.time_s = world->Time();
    const TrackPoint t = track.Position();
    camera.Render(world->HeadPose(), {t.x, t.y, config.target.radius_m}, reading.image);
    reading.proprioception.resize(static_cast<size_t>(2 * joints + 1));
    for (int k = 0; k < joints; ++k) {
      reading.proprioception[static_cast<size_t>(k)] = world->JointAngle(k);
      reading.proprioception[static_cast<size_t>(joints + k)] = targets[static_cast<size_t>(k)];
    }
    const auto v = world->HeadVelocityXY();
    reading.proprioception.back() = std::hypot(v[0], v[1]);
  }

  SnakeScenarioConfig config;
  int joints;
  SlitheringGait gait;
  SnakeCamera camera;
  TargetTrack track;
  std::unique_ptr<SnakeWorld> world;
  std::vector<double> targets;  // commanded joint targets of the last physics step
  SensorReading reading;
};

SnakeEnv::SnakeEnv(SnakeScenarioConfig config)
    : impl_(std::make_unique<Impl>(std::move(config))) {
  Reset(0);
}

SnakeEnv::~SnakeEnv() = default;

void SnakeEnv::Reset(uint64_t seed) {
  Impl& m = *impl_;
  std::mt19937_64 rng(seed);
  m.track = TargetTrack(m.config.track, rng());
  const auto solver_seed = static_cast<unsigned long>(rng());
  m.world.reset();  // the old world's ODE objects go before the new ones are made
  m.world = std::make_unique<SnakeWorld>(m.config.robot, solver_seed);
  m.gait.Reset();
  std::fill(m.targets.begin(), m.targets.end(), 0.0);
  m.reading = SensorReading{};
  m.Observe();
}

StepOutcome SnakeEnv::Step(std::span<const double> action) {
  Impl& m = *impl_;
  const int size = ActionSize();
  if (static_cast<int>(action.size()) != size) {
    throw std::invalid_argument("SnakeEnv::Step: expected " + std::to_string(size) +
                                " action values, got " + std::to_string(action.size()));
  }
  for (double a : action) {
    if (!std::isfinite(a)) throw std::invalid_argument("SnakeEnv::Step: action must be finite");
  }
  const SlitheringGaitConfig& g = m.config.gait;
  GaitCommand command;
  switch (m.config.mode) {
    case SnakeControlMode::kDirect:
      for (int k = 0; k < m.joints; ++k) m.targets[static_cast<size_t>(k)] = m.Clip(action[k]);
      break;
    case SnakeControlMode::kIndirectPlus:
      // Offsets from Table 3.1's gait: an action of 0 is the nominal frequency and amplitude.
      command.frequency_scale = std::clamp(1.0 + g.scale_action_gain * action[1],
                                           g.min_frequency_scale, g.max_frequency_scale);
      command.amplitude_scale = std::clamp(1.0 + g.scale_action_gain * action[2],
                                           g.min_amplitude_scale, g.max_amplitude_scale);
      [[fallthrough]];
    case SnakeControlMode::kIndirect:
      command.bias = std::clamp(action[0], -g.max_bias, g.max_bias);
      break;
  }

  const TrackPoint target = m.track.Position();
  const double before = Distance(m.world->HeadXY(), target);
  const bool indirect = m.config.mode != SnakeControlMode::kDirect;
  for (int s = 0; s < m.config.robot.physics_substeps; ++s) {
    if (indirect) {
      m.gait.Advance(m.config.robot.physics_dt_s, command, m.targets);
      for (double& t : m.targets) t = m.Clip(t);
    }
    m.world->Substep(m.targets);
  }
  const auto head = m.world->HeadXY();
  const double after = Distance(head, target);
  m.track.Advance(TrackPoint{head[0], head[1]});
  ++m.reading.step;
  m.Observe();

  StepOutcome out;
  out.terms = {{"distance_decrease", before - after}};
  out.reward = before - after;
  const double now = Distance(head, m.track.Position());
  if (now > m.config.episode.failure_distance_m) {
    out.terminated = true;
  } else if (m.track.Finished()) {
    out.terminated = true;
    out.success = true;
  } else if (m.reading.step >= MaxSteps()) {
    out.truncated = true;
    out.success = true;
  }
  return out;
}

const SensorReading& SnakeEnv::Reading() const { return impl_->reading; }

NamedValues SnakeEnv::GroundTruth() const {
  const Impl& m = *impl_;
  const auto head = m.world->HeadXY();
  const TrackPoint t = m.track.Position();
  const double heading = m.world->HeadYaw();
  double bearing = std::atan2(t.y - head[1], t.x - head[0]) - heading;
  bearing = std::remainder(bearing, 2.0 * std::numbers::pi);
  const auto v = m.world->HeadVelocityXY();
  NamedValues truth = {
      {"head_x_m", head[0]},
      {"head_y_m", head[1]},
      {"target_x_m", t.x},
      {"target_y_m", t.y},
      {"distance_m", Distance(head, t)},
      {"heading_rad", heading},
      {"target_bearing_rad", bearing},
      {"head_speed_mps", std::hypot(v[0], v[1])},
  };
  const int links = m.world->Links();
  truth.reserve(truth.size() + 2 * static_cast<size_t>(links));
  for (int k = 0; k < links; ++k) {
    const auto p = m.world->LinkXY(k);
    const std::string prefix = "link_" + std::to_string(k);
    truth.emplace_back(prefix + "_x_m", p[0]);
    truth.emplace_back(prefix + "_y_m", p[1]);
  }
  return truth;
}

int SnakeEnv::ActionSize() const {
  return SnakeActionSize(impl_->config.mode, impl_->config.robot);
}

int SnakeEnv::MaxSteps() const { return impl_->config.episode.max_steps; }

double SnakeEnv::ControlPeriod() const {
  return impl_->config.robot.physics_dt_s * impl_->config.robot.physics_substeps;
}

const SnakeScenarioConfig& SnakeEnv::Config() const { return impl_->config; }

int SnakeEnv::Joints() const { return impl_->joints; }

}  // namespace pursuit::sim
