// MobileEnv: glue between the office (office.hpp), the drive in ODE (mobile_world.hpp), the
// camera (mobile_camera.hpp), the veto and the reward tables.
//
// Reset(seed): mt19937_64(seed) draws, in this order, the start pose (until the carpet just ahead
// is in view and the robot is clear of everything), for mobile/servo the target's image position
// (until it is on the floor, unoccluded and detected by the carpet grid), and the noise seed.
// Step(a): clip -> veto -> physics_substeps ODE steps -> traces -> render -> grid -> reward.
#include "pursuit/robots/mobile/mobile_env.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "mobile_camera.hpp"
#include "mobile_world.hpp"
#include "office.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/robots/mobile/carpet_grid.hpp"
#include "pursuit/robots/mobile/mobile_rewards.hpp"
#include "pursuit/robots/mobile/mobile_veto.hpp"

namespace pursuit::sim {

namespace {

constexpr int kStartTries = 400;
constexpr int kTargetTries = 50;  // image positions per start pose
constexpr double kStartClearanceM = 0.5;  // beyond the body's radius

void Check(std::vector<std::string>& p, bool ok, const std::string& field, const std::string& req) {
  if (!ok) p.push_back(field + ": must be " + req);
}

std::string Number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void Validate(const MobileScenarioConfig& c) {
  std::vector<std::string> p;
  Check(p, c.control_hz > 0.0, "control_hz", "> 0");
  Check(p, c.physics_substeps >= 1, "physics_substeps", ">= 1");
  Check(p, c.episode_s > 0.0, "episode_s", "> 0");
  Check(p, c.trace_smoothing >= 0.0 && c.trace_smoothing < 1.0, "trace_smoothing", "in [0, 1)");
  Check(p, c.camera.width >= 56 && c.camera.height >= 40, "camera.width/height",
        "at least 56 x 40 (the carpet grid's 7 x 5 cells of 8 px)");
  Check(p, c.camera.pitch_deg > 0.0 && c.camera.pitch_deg < 90.0, "camera.pitch_deg",
        "in (0, 90): the camera looks forward and down");
  Check(p, c.drive.max_translation_mps > 0.0, "drive.max_translation_mps", "> 0");
  Check(p, c.drive.max_rotation_radps > 0.0, "drive.max_rotation_radps", "> 0");
  Check(p, c.drive.max_translation_accel > 0.0, "drive.max_translation_accel", "> 0");
  Check(p, c.drive.max_rotation_accel > 0.0, "drive.max_rotation_accel", "> 0");
  Check(p, c.ir.beams >= 4, "ir.beams", ">= 4");
  Check(p, c.goal_row_frac > 0.0 && c.goal_row_frac < 1.0, "goal_row_frac", "in (0, 1)");
  Check(p, c.layout.ir_invisible_pillars <= c.layout.pillars, "layout.ir_invisible_pillars",
        "<= layout.pillars");
  if (c.target_px.size() == 2) {
    const bool inside = c.target_px[0] >= 0 && c.target_px[0] <= c.camera.width - 1 &&
                        c.target_px[1] >= 0 && c.target_px[1] <= c.camera.height - 1;
    if (!inside) {
      p.push_back("target_px: (" + Number(c.target_px[0]) + ", " + Number(c.target_px[1]) +
                  ") is outside the " +
                  std::to_string(c.camera.width) + " x " + std::to_string(c.camera.height) +
                  " image (u in [0, width - 1], v in [0, height - 1])");
    }
  } else if (!c.target_px.empty()) {
    p.push_back("target_px: must be [u, v] (2 values), or absent for a random place in view");
  }
  if (!p.empty()) {
    for (auto& problem : p) problem = "mobile scenario '" + c.name + "': " + problem;
    throw core::ConfigError(std::move(p));
  }
}

Office MakeOffice(const MobileScenarioConfig& c) {
  try {
    OfficeLayoutConfig layout = c.layout;
    if (c.task == MobileTask::kServo) layout.objects = 0;  // the one target is placed per episode
    return GenerateOffice(layout);
  } catch (const std::invalid_argument& e) {
    throw core::ConfigError({"mobile scenario '" + c.name + "': " + e.what()});
  }
}

}  // namespace

struct MobileEnv::Impl {
  explicit Impl(MobileScenarioConfig c)
      : config((Validate(c), std::move(c))),
        office(MakeOffice(config)),
        camera(config.camera, config.layout.seed),
        env_grid(perception::CarpetGridConfig{}) {}

  double GoalU() const { return 0.5 * (config.camera.width - 1); }
  double GoalV() const { return config.goal_row_frac * (config.camera.height - 1); }

  // The bottom-centre grid cell sees open carpet from `pose` (the template comes from there).
  bool CarpetAhead(const MobilePose& at) const {
    const double cw = config.camera.width / 7.0, ch = config.camera.height / 5.0;
    for (double fu : {0.1, 0.5, 0.9}) {
      for (double fv : {0.1, 0.5, 0.9}) {
        const double u = (3 + fu) * cw, v = (4 + fv) * ch;
        const auto floor = camera.FloorPointAt(at, u, v);
        if (!floor) return false;
        const auto [x, y] = *floor;
        if (x < 0 || y < 0 || x > office.width_m || y > office.depth_m) return false;
        if (ClearanceAt(office, x, y) < 0.05 || ObjectClearanceAt(office, x, y) < 0.1) return false;
        if (camera.Occluded(office, at, x, y, 0.0)) return false;
      }
    }
    return true;
  }

  MobilePose DrawStart(std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> ux(0.0, office.width_m), uy(0.0, office.depth_m);
    std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
    for (int i = 0; i < kStartTries; ++i) {
      const MobilePose start{ux(rng), uy(rng), yaw(rng)};
      if (ClearanceAt(office, start.x, start.y) < config.drive.radius_m + kStartClearanceM) continue;
      if (ObjectClearanceAt(office, start.x, start.y) < config.drive.radius_m + 0.2) continue;
      if (CarpetAhead(start)) return start;
    }
    throw core::ConfigError({"mobile scenario '" + config.name +
                             "': no start pose has carpet in view just ahead of the robot (" +
                             std::to_string(kStartTries) +
                             " tried); the layout leaves no open carpet, or the camera does not "
                             "see the floor (camera.pitch_deg, camera.height_m)"});
  }

  // Places the servo target at an image position; true when it is on open floor, unoccluded,
  // and the carpet grid detects it there.
  bool PlaceTarget(double u, double v) {
    const auto floor = camera.FloorPointAt(pose, u, v);
    if (!floor) return false;
    const auto [x, y] = *floor;
    const double r = config.layout.object_radius_m;
    if (x < r || y < r || x > office.width_m - r || y > office.depth_m - r) return false;
    if (ClearanceAt(office, x, y) < r + 0.1) return false;
    if (camera.Occluded(office, pose, x, y, config.layout.object_height_m)) return false;
    const auto& lc = config.layout;
    office.objects = {Column{ColumnKind::kObject, x, y, r, lc.object_height_m,
                             {lc.object_bgr[0], lc.object_bgr[1], lc.object_bgr[2]}, false,
                             false}};
    perception::CarpetGridProcessor probe(env_grid.Config());
    const auto result = probe.Process(camera.Render(office, pose));
    const auto p = camera.Project(pose, x, y, lc.object_height_m / 2);
    const int col = static_cast<int>(p->u / (config.camera.width / 7.0));
    const int row = static_cast<int>(p->v / (config.camera.height / 5.0));
    for (const auto& cell : result.targets) {
      if (cell.col == col && cell.row == row) return true;
    }
    office.objects.clear();
    return false;
  }

  // A target in view from the current pose; false when none could be placed.
  bool DrawTarget(std::mt19937_64& rng) {
    if (config.target_px.size() == 2) return PlaceTarget(config.target_px[0], config.target_px[1]);
    const double m = config.target_margin_px;
    std::uniform_real_distribution<double> uu(m, config.camera.width - 1 - m);
    std::uniform_real_distribution<double> uv(m, config.camera.height - 1 - m);
    for (int i = 0; i < kTargetTries; ++i) {
      if (PlaceTarget(uu(rng), uv(rng))) return true;
    }
    return false;
  }

  // The object the servo reward is about: in view, nearest the goal position. Index or -1.
  int CurrentTarget(double& x, double& y) const {
    int best = -1;
    double best_d = 0;
    for (size_t i = 0; i < office.objects.size(); ++i) {
      const auto& o = office.objects[i];
      const auto p = camera.Project(pose, o.x, o.y, o.height / 2);
      if (!p || !camera.InImage(*p) || camera.Occluded(office, pose, o.x, o.y, o.height)) continue;
      const double ex = (p->u - GoalU()) / (config.camera.width / 2.0);
      const double ey = (p->v - GoalV()) / (config.camera.height / 2.0);
      const double d = ex * ex + ey * ey;
      if (best < 0 || d < best_d) {
        best = static_cast<int>(i);
        best_d = d;
        x = ex;
        y = ey;
      }
    }
    return best;
  }

  void Observe() {
    reading.time_s = reading.step / config.control_hz;
    cv::Mat image = camera.Render(office, pose);
    camera.AddNoise(image, noise_rng);
    reading.image = image;
    const auto& d = config.drive;
    reading.proprioception = {world->MeasuredTranslation() / d.max_translation_mps,
                              world->MeasuredRotation() / d.max_rotation_radps,
                              trace_t / d.max_translation_mps, trace_r / d.max_rotation_radps};
    // Table 1's carpet term is the only reader of the env's own grid: mobile/servo skips it.
    if (config.task != MobileTask::kServo) grid = env_grid.Process(image).processed;
    // The ring's readings of this state: the next step's veto and this step's ground truth.
    ir = world->InfraRed();
    target = CurrentTarget(target_x, target_y);
  }

  MobileScenarioConfig config;
  Office office;
  MobileCamera camera;
  perception::CarpetGridProcessor env_grid;
  std::unique_ptr<MobileWorld> world;
  MobilePose pose;
  cv::RNG noise_rng;
  SensorReading reading;
  perception::CarpetGrid grid{};
  std::vector<double> ir;  // infra-red ranges in the current state
  double trace_t = 0, trace_r = 0;
  int target = -1;
  double target_x = 0, target_y = 0;
  int goal_steps = 0;     // consecutive steps at the goal
  bool reached_goal = false;
  int reached = 0;        // forage: objects reached and removed
  int vetoes = 0, collisions = 0;
  bool was_in_contact = false;
  bool vetoed = false, collided = false;
  double step_distance = 0;
  Office pristine;        // forage: the objects before any was removed
};

MobileEnv::MobileEnv(MobileScenarioConfig config)
    : impl_(std::make_unique<Impl>(std::move(config))) {
  impl_->pristine = impl_->office;
  Reset(0);
}

MobileEnv::~MobileEnv() = default;

void MobileEnv::Reset(uint64_t seed) {
  Impl& m = *impl_;
  std::mt19937_64 rng(seed);
  m.office = m.pristine;
  m.pose = m.DrawStart(rng);
  if (m.config.task == MobileTask::kServo) {
    // From some start poses no target can be seen on open carpet (facing a pillar close by):
    // such a pose is drawn again, up to kStartTries times.
    for (int tries = 1; !m.DrawTarget(rng); ++tries) {
      if (tries == kStartTries) {
        throw core::ConfigError({"mobile scenario '" + m.config.name + "': " +
                                 (m.config.target_px.size() == 2
                                      ? "target_px does not show a target on open carpet from "
                                        "any start pose"
                                      : "no start pose shows a target the carpet grid detects")});
      }
      m.pose = m.DrawStart(rng);
    }
  }
  m.noise_rng = cv::RNG(rng());
  m.world = std::make_unique<MobileWorld>(m.office, m.config.drive, m.config.ir, m.pose);
  m.env_grid.Reset();
  m.trace_t = m.trace_r = 0;
  m.goal_steps = 0;
  m.reached_goal = false;
  m.reached = 0;
  m.vetoes = m.collisions = 0;
  m.was_in_contact = false;
  m.vetoed = m.collided = false;
  m.step_distance = 0;
  m.reading = SensorReading{};
  m.Observe();
}

StepOutcome MobileEnv::Step(std::span<const double> action) {
  if (action.size() != 2) {
    throw std::invalid_argument("MobileEnv::Step: expected 2 action values (T, R), got " +
                                std::to_string(action.size()));
  }
  if (!std::isfinite(action[0]) || !std::isfinite(action[1])) {
    throw std::invalid_argument("MobileEnv::Step: action must be finite");
  }
  Impl& m = *impl_;
  const auto& d = m.config.drive;
  const double T = std::clamp(action[0], -1.0, 1.0) * d.max_translation_mps;
  const double R = std::clamp(action[1], -1.0, 1.0) * d.max_rotation_radps;
  const VetoedAction executed =
      ApplyVeto(T, R, m.ir, m.world->MeasuredTranslation(), m.config.ir, d);
  m.vetoed = executed.vetoed;
  if (m.vetoed) {
    ++m.vetoes;
    // The seed's audible warning: every intervention of the hard-wired behaviour is logged.
    core::Logger("veto")->info("infra-red veto at step {} ({:.2f}, {:.2f}): ({:.2f}, {:.2f}) -> "
                               "({:.2f}, {:.2f}), {} this episode",
                               m.reading.step, m.pose.x, m.pose.y, T / d.max_translation_mps,
                               R / d.max_rotation_radps, executed.T / d.max_translation_mps,
                               executed.R / d.max_rotation_radps, m.vetoes);
  }

  const MobilePose before = m.world->Pose();
  const double dt = 1.0 / (m.config.control_hz * m.config.physics_substeps);
  bool contact = false;
  for (int i = 0; i < m.config.physics_substeps; ++i) {
    m.world->Substep(dt, executed.T, executed.R);
    contact = contact || m.world->InContact();
  }
  m.collided = contact && !m.was_in_contact;
  if (m.collided) ++m.collisions;
  m.was_in_contact = contact;
  m.pose = m.world->Pose();
  m.step_distance = std::hypot(m.pose.x - before.x, m.pose.y - before.y);
  const double s = m.config.trace_smoothing;
  m.trace_t = s * m.trace_t + (1 - s) * executed.T;
  m.trace_r = s * m.trace_r + (1 - s) * executed.R;
  ++m.reading.step;
  m.Observe();

  const double t = m.reading.proprioception[0], r = m.reading.proprioception[1];
  const double Tn = executed.T / d.max_translation_mps, Rn = executed.R / d.max_rotation_radps;
  const auto& w = m.config.reward;
  StepOutcome out;
  if (executed.vetoed) out.executed_action = {Tn, Rn};
  const bool at_goal = m.target >= 0 && std::abs(m.target_x) * m.config.camera.width / 2.0 <=
                                            m.config.goal_tolerance_px &&
                       std::abs(m.target_y) * m.config.camera.height / 2.0 <=
                           m.config.goal_tolerance_px;
  m.goal_steps = at_goal ? m.goal_steps + 1 : 0;
  const bool goal_now = m.goal_steps >= m.config.goal_hold_steps;
  if (goal_now) m.reached_goal = true;

  const RewardTerms zero_servo{{"position", 0.0}, {"energy", 0.0}, {"servo_smooth", 0.0}};
  const auto servo_terms = [&] { return ServoRewardTerms(m.target_x, m.target_y, t, r, Tn, Rn, w); };
  switch (m.config.task) {
    case MobileTask::kWander:
      out.terms = WanderRewardTerms(m.grid, t, r, Tn, Rn, w);
      break;
    case MobileTask::kServo:
      if (m.target >= 0) {
        out.terms = servo_terms();
        out.terms.emplace_back("lost", 0.0);
      } else {
        out.terms = zero_servo;
        out.terms.emplace_back("lost", -w.lost);
        out.terminated = true;  // the target left the view
      }
      break;
    case MobileTask::kForage: {
      const RewardTerms wander = WanderRewardTerms(m.grid, t, r, Tn, Rn, w);
      const bool servoing = m.target >= 0;
      out.terms = servoing ? servo_terms() : zero_servo;
      for (const auto& term : wander) out.terms.emplace_back(term.first, servoing ? 0.0 : term.second);
      if (goal_now && m.target >= 0) {  // reached: the object is taken away
        m.office.objects.erase(m.office.objects.begin() + m.target);
        ++m.reached;
        m.goal_steps = 0;
        m.target = m.CurrentTarget(m.target_x, m.target_y);
        if (m.office.objects.empty()) out.terminated = true;
      }
      break;
    }
  }
  out.reward = Sum(out.terms);
  out.truncated = !out.terminated && m.reading.step >= MaxSteps();
  out.success = m.config.task == MobileTask::kWander ? m.collisions == 0
                : m.config.task == MobileTask::kServo ? m.reached_goal
                                                      : m.reached > 0;
  return out;
}

const SensorReading& MobileEnv::Reading() const { return impl_->reading; }

NamedValues MobileEnv::GroundTruth() const {
  const Impl& m = *impl_;
  return {
      {"x_m", m.pose.x},
      {"y_m", m.pose.y},
      {"yaw_rad", m.pose.yaw},
      {"vetoed", m.vetoed ? 1.0 : 0.0},
      {"collided", m.collided ? 1.0 : 0.0},
      {"distance_m", m.step_distance},
      {"in_view", m.target >= 0 ? 1.0 : 0.0},
      {"target_x", m.target >= 0 ? m.target_x : 0.0},
      {"target_y", m.target >= 0 ? m.target_y : 0.0},
      {"at_goal", m.goal_steps >= m.config.goal_hold_steps ? 1.0 : 0.0},
      {"reached", static_cast<double>(m.reached)},
      {"ir_min_m", *std::min_element(m.ir.begin(), m.ir.end())},
  };
}

int MobileEnv::MaxSteps() const {
  return static_cast<int>(std::lround(impl_->config.episode_s * impl_->config.control_hz));
}

double MobileEnv::ControlPeriod() const { return 1.0 / impl_->config.control_hz; }

const MobileScenarioConfig& MobileEnv::Config() const { return impl_->config; }

std::vector<MobileEnv::Outline> MobileEnv::Outlines() const {
  const Impl& m = *impl_;
  std::vector<Outline> out;
  for (const auto& w : m.office.walls) out.push_back({"wall", {w.x0, w.y0, w.x1, w.y1}});
  for (const auto& c : m.office.columns) {
    const std::string kind = c.kind == ColumnKind::kPot ? "pot"
                             : c.ir_visible              ? "pillar"
                                                         : "dark_pillar";
    out.push_back({kind, {c.x, c.y, c.radius}});
  }
  for (const auto& c : m.office.objects) out.push_back({"object", {c.x, c.y, c.radius}});
  return out;
}

int MobileEnv::Collisions() const { return impl_->collisions; }

}  // namespace pursuit::sim
