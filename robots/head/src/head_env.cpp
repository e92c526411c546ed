// HeadEnv: glue between the physics (HeadWorld), the target schedule (pendulum or HandTarget),
// the camera (HeadCamera) and the reward terms of seed 000 (head_config.hpp, HeadRewardWeights).
//
// Reset(seed): mt19937_64(seed) draws, in this order, the pendulum's release amplitude and sign,
// the hand target's visiting order, and the image noise generator's seed.
// Step(a): clip a to +-max_velocity -> physics_substeps ODE steps -> ground truth -> render ->
// reward from the true pixel error after the step.

#include "pursuit/robots/head/head_env.hpp"

#include <cmath>
#include <deque>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hand_target.hpp"
#include "head_camera.hpp"
#include "head_servo.hpp"
#include "head_world.hpp"
#include "pursuit/core/errors.hpp"

namespace pursuit::sim {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

void Check(std::vector<std::string>& problems, bool ok, const std::string& field,
           const std::string& requirement) {
  if (!ok) problems.push_back(field + ": must be " + requirement);
}

// All problems of a scenario config at once (core::ConfigError), so the user fixes them together.
void Validate(const HeadScenarioConfig& c) {
  std::vector<std::string> p;
  Check(p, c.control_hz > 0.0, "control_hz", "> 0");
  Check(p, c.physics_substeps >= 1, "physics_substeps", ">= 1");
  Check(p, c.episode_s > 0.0, "episode_s", "> 0");
  Check(p, c.target_radius_m > 0.0, "target_radius_m", "> 0");
  Check(p, c.camera.width > 0 && c.camera.width <= 4096, "camera.width", "in [1, 4096]");
  Check(p, c.camera.height > 0 && c.camera.height <= 4096, "camera.height", "in [1, 4096]");
  Check(p, c.camera.hfov_deg > 0.0 && c.camera.hfov_deg < 170.0, "camera.hfov_deg",
        "in (0, 170)");
  Check(p, c.camera.noise_std >= 0.0, "camera.noise_std", ">= 0");
  Check(p, c.joint.max_velocity > 0.0, "joint.max_velocity", "> 0");
  Check(p, c.joint.max_acceleration > 0.0, "joint.max_acceleration", "> 0");
  Check(p, c.joint.lower_limit < c.joint.upper_limit, "joint.lower_limit",
        "< joint.upper_limit");
  Check(p, c.joint.slow_zone >= 0.0, "joint.slow_zone", ">= 0");
  Check(p, c.joint.max_torque > 0.0, "joint.max_torque", "> 0");
  Check(p, c.board.distance_m > 0.0, "board.distance_m", "> 0");
  Check(p, c.board.texture_contrast >= 0.0, "board.texture_contrast", ">= 0");
  if (c.target == HeadTargetKind::kSwing) {
    Check(p, c.pendulum.length_m > 0.0, "pendulum.length_m", "> 0");
    Check(p, c.pendulum.distance_m > 0.0, "pendulum.distance_m", "> 0");
    Check(p, c.pendulum.amplitude_min_deg <= c.pendulum.amplitude_max_deg,
          "pendulum.amplitude_min_deg", "<= pendulum.amplitude_max_deg");
    Check(p, c.pendulum.amplitude_max_deg < 90.0, "pendulum.amplitude_max_deg", "< 90");
    Check(p, c.pendulum.linear_damping >= 0.0 && c.pendulum.linear_damping < 1.0,
          "pendulum.linear_damping", "in [0, 1)");
  } else {
    Check(p, !c.hand.bearings_deg.empty(), "hand.bearings_deg", "non-empty");
    for (double b : c.hand.bearings_deg) {
      Check(p, std::abs(b) < 80.0, "hand.bearings_deg", "within (-80, 80) degrees");
    }
    Check(p, c.hand.hold_s > 0.0, "hand.hold_s", "> 0");
    Check(p, c.hand.distance_m > 0.0, "hand.distance_m", "> 0");
  }
  if (!p.empty()) {
    for (auto& problem : p) problem = "head scenario '" + c.name + "': " + problem;
    throw core::ConfigError(std::move(p));
  }
}

}  // namespace

struct HeadEnv::Impl {
  explicit Impl(HeadScenarioConfig c)
      : config((Validate(c), std::move(c))),
        camera(config.camera, config.board, config.target_radius_m) {}

  Vec3 TargetPosition() const {
    if (hand) return hand->PositionAt(reading.time_s);
    return *world->PendulumPosition();
  }

  // Ground truth and the frame for the current state; `first` after a reset (dx = 0).
  void Observe(bool first) {
    reading.time_s = reading.step / config.control_hz;
    const Vec3 target = TargetPosition();
    const double angle = world->JointAngle();
    bearing_rad = std::atan2(target[0], target[2]);
    const double x_px = camera.FocalLengthPx() * std::tan(bearing_rad - angle);
    dx_px = first ? 0.0 : x_px - target_x_px;
    target_x_px = x_px;
    in_view = camera.InImage(camera.Project(target, angle));
    cv::Mat image = camera.RenderClean(angle, std::span<const Vec3>(&target, 1));
    camera.AddNoise(image, noise_rng);
    reading.image = image;
    reading.proprioception = {angle, command};
  }

  HeadScenarioConfig config;
  HeadCamera camera;
  std::unique_ptr<HeadWorld> world;
  std::optional<HandTarget> hand;
  cv::RNG noise_rng;
  SensorReading reading;
  double command = 0.0;  // last clipped velocity command, rad/s
  double applied = 0.0;  // the command the servo is executing (older by action_delay_steps)
  std::deque<double> in_flight;  // commands sent but not yet reaching the servo
  double bearing_rad = 0.0;
  double target_x_px = 0.0;
  double dx_px = 0.0;
  bool in_view = false;
};

HeadEnv::HeadEnv(HeadScenarioConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {
  Reset(0);
}

HeadEnv::~HeadEnv() = default;

void HeadEnv::Reset(uint64_t seed) {
  Impl& m = *impl_;
  std::mt19937_64 rng(seed);
  std::optional<double> release;
  if (m.config.target == HeadTargetKind::kSwing) {
    std::uniform_real_distribution<double> amplitude(m.config.pendulum.amplitude_min_deg,
                                                     m.config.pendulum.amplitude_max_deg);
    const double magnitude = amplitude(rng) * kDegToRad;
    release = (rng() & 1U) != 0U ? magnitude : -magnitude;
    m.hand.reset();
  } else {
    m.hand.emplace(m.config.hand, rng);
  }
  m.noise_rng = cv::RNG(rng());
  m.world = std::make_unique<HeadWorld>(m.config, release);
  m.command = 0.0;
  m.applied = 0.0;
  m.in_flight.clear();
  m.reading = SensorReading{};
  m.Observe(/*first=*/true);
}

StepOutcome HeadEnv::Step(std::span<const double> action) {
  if (action.size() != 1) {
    throw std::invalid_argument("HeadEnv::Step: expected 1 action value, got " +
                                std::to_string(action.size()));
  }
  if (!std::isfinite(action[0])) {
    throw std::invalid_argument("HeadEnv::Step: action must be finite");
  }
  Impl& m = *impl_;
  const double previous = m.command;
  m.command = ClipVelocityCommand(action[0], m.config.joint);
  // A real head acts on a command a frame or more after the frame it was computed from.
  m.in_flight.push_back(m.command);
  if (static_cast<int>(m.in_flight.size()) > m.config.action_delay_steps) {
    m.applied = m.in_flight.front();
    m.in_flight.pop_front();
  }
  m.world->StepControl(m.applied);
  ++m.reading.step;
  m.Observe(/*first=*/false);

  const HeadRewardWeights& w = m.config.reward;
  const double half_width = m.config.camera.width / 2.0;
  StepOutcome out;
  out.terms = {
      {"smooth_joint", -w.smooth_joint * std::abs(m.command - previous)},
      {"position", -w.position * std::abs(m.target_x_px) / half_width},
      {"target_velocity", -w.target_velocity * std::abs(m.dx_px) / half_width},
  };
  for (const auto& term : out.terms) out.reward += term.second;
  out.truncated = m.reading.step >= MaxSteps();
  out.success = out.truncated && m.in_view;
  return out;
}

const SensorReading& HeadEnv::Reading() const { return impl_->reading; }

NamedValues HeadEnv::GroundTruth() const {
  const Impl& m = *impl_;
  return {
      {"target_bearing_rad", m.bearing_rad},
      {"joint_angle_rad", m.world->JointAngle()},
      {"target_x_px", m.target_x_px},
      {"target_dx_px", m.dx_px},
      {"in_view", m.in_view ? 1.0 : 0.0},
  };
}

int HeadEnv::MaxSteps() const {
  return static_cast<int>(std::lround(impl_->config.episode_s * impl_->config.control_hz));
}

double HeadEnv::ControlPeriod() const { return 1.0 / impl_->config.control_hz; }

const HeadScenarioConfig& HeadEnv::Config() const { return impl_->config; }

double HeadEnv::FocalLengthPx() const { return impl_->camera.FocalLengthPx(); }

}  // namespace pursuit::sim
