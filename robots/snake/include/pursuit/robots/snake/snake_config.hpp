#pragma once
// Configuration of the planar wheeled snake world (seed 002: a 32x32 vision sensor in the head of
// a 9-link snake, slithering gait of eqs. 3.1-3.3, red sphere target on a track). Plain structs
// with documented defaults; YAML is mapped onto them elsewhere (one place, like the head's).
//
// World frame: z up, the ground is the plane z = 0, the snake starts stretched along the x axis
// with its head link centred on the origin looking along +x, y is to the snake's left. Angles and
// headings are counter-clockwise positive seen from above (a positive heading change is a left
// turn). Joint k (k = 0 nearest the head) joins link k (head side) and link k+1 (tail side); its
// angle is the head-side link's yaw relative to the tail-side link, so a positive constant angle
// on every joint curls the body to the left.

#include <array>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace pursuit::sim {

inline constexpr double kSnakeDegToRad = std::numbers::pi / 180.0;

// What the agent's action vector means (SnakeEnv::ActionSize follows from it).
enum class SnakeControlMode {
  // 8 values: joint target angles in rad, each clipped to +-joint_limit_rad (seed 002 §4.3).
  kDirect,
  // 1 value: the gait's bias b, clipped to [-10, 10] (seed 002 §4.2); the gait of eqs. 3.1-3.3
  // runs inside the env at every physics step with Table 3.1's other parameters.
  kIndirect,
  // 3 values: bias b in [-10, 10], then the frequency and amplitude scales' offsets from 1 in
  // units of scale_action_gain (0 is Table 3.1's gait). The frequency scale in
  // [min_frequency_scale, max_frequency_scale] multiplies omega (the phase is integrated, so
  // changing it never jumps the wave); the amplitude scale in [min_amplitude_scale,
  // max_amplitude_scale] multiplies every A_i. Each is clipped to its range. Our extension: the
  // thesis' conclusion asks for exactly this control.
  kIndirectPlus,
};

// The robot: the same group's snake (seeds/README.md), 9 links with 8 yaw joints. The passive
// wheels are modelled as anisotropic Coulomb friction of each box link on the ground (ODE contact
// friction pyramid, friction proportional to the normal force): low along the link (wheels roll)
// and high across it (wheels do not slide sideways). See snake_world.cpp for why not real wheels.
struct SnakeRobotConfig {
  int links = 9;                 // head + 8 modules; joints = links - 1 (K = 8 in Table 3.1)
  double link_length_m = 0.35;   // m in Table 3.1
  double link_width_m = 0.20;    // seed 002 §4.1.1
  double link_height_m = 0.15;   // seed 002 §4.1.1
  double link_mass_kg = 1.0;     // per link (not given by the thesis)
  double joint_limit_rad = 90.0 * kSnakeDegToRad;  // +-, mechanical stops and target clipping
  // Position servo on each hinge, as a velocity motor: vel = gain * (target - angle), clipped to
  // +-servo_max_velocity, applied with at most servo_max_force (ODE dParamFMax).
  double servo_gain = 20.0;          // 1/s
  double servo_max_velocity = 15.0;  // rad/s (Table 3.1's gait peaks at about 9 rad/s)
  double servo_max_force = 20.0;     // N m
  double friction_along = 0.02;      // friction coefficient along the link (rolling wheels)
  double friction_across = 1.0;      // friction coefficient across the link
  double physics_dt_s = 0.0125;      // ODE QuickStep step
  int physics_substeps = 4;          // physics steps per 50 ms control step
  int quickstep_iterations = 20;     // dWorldSetQuickStepNumIterations
};

// Slithering gait, eqs. 3.1-3.3 with Table 3.1's values and the corrections of seeds/README.md:
//   A_i     = a * amplitude_scale * (i * y / K + z)                      (3.1, corrected)
//   phi_i   = offset(b) + A_i * cos(phase - delta * i),  phase = integral of omega * freq_scale dt
//   theta_i = phi_i * (1 - exp(p * t))                                   (3.3), t in seconds
// then the head correction ("the head angle is set to the mean angle of all other angles", so
// that the head faces the direction of motion) overrides theta_0, see SnakeHeadCorrection.
//
// Bias reading (seeds/README.md): the thesis calls b a turning radius (|b| = 0.5 turns sharply,
// larger |b| goes straighter, b > 0 turns left), which b as a raw joint offset contradicts. We
// read it as the per-joint offset of a body bent on a circle of radius |b|:
//   offset(b) = module_length_m / b                                   for |b| >= bias_min_radius_m
//   offset(b) = module_length_m * b / bias_min_radius_m^2             for |b| <  bias_min_radius_m
// i.e. continuous and odd, largest at |b| = bias_min_radius_m and 0 at b = 0 (straight ahead, so
// a policy's mean action of 0 goes straight). b > 0 turns left; |b| is roughly the turning radius
// in metres from 2 up (measured radii: docs/results/snake-ppo.md, "Snake world").
// How the head joint (joint 0) is set after eq. 3.3 (each option's measured head swing:
// docs/results/snake-ppo.md, "Snake world").
enum class SnakeHeadCorrection {
  kNone,             // theta_0 from eqs. 3.1-3.3 like every other joint
  kJointMean,        // theta_0 = -mean(theta_1 .. theta_{K-1}): the literal reading, barely helps
  kBodyMeanHeading,  // theta_0 = -sum_{i>=1} (K - i) theta_i / K: the head's yaw equals the mean
                     // yaw of all K + 1 links, i.e. the body's direction of travel
};

struct SlitheringGaitConfig {
  double amplitude_rad = 60.0 * kSnakeDegToRad;    // a
  double phase_shift_rad = 60.0 * kSnakeDegToRad;  // delta (lambda in eq. 3.2)
  double omega_rad_s = 2.95 * std::numbers::pi;    // about 1.5 Hz, t in seconds
  double reduction_y = 0.5;                        // y (y = 0, z = 1 disables the reduction)
  double reduction_z = 0.5;                        // z
  double smoothness_p = -0.3;                      // p, 1/s: 1 - e^{pt} is 0.78 after 5 s
  double module_length_m = 0.35;                   // m, for the bias reading
  double bias_min_radius_m = 0.5;                  // see the bias reading above
  double max_bias = 10.0;                          // action range of b: [-max_bias, max_bias]
  SnakeHeadCorrection head_correction = SnakeHeadCorrection::kBodyMeanHeading;
  // kIndirectPlus ranges.
  double min_frequency_scale = 0.25;
  double max_frequency_scale = 1.5;
  double min_amplitude_scale = 0.0;
  double max_amplitude_scale = 1.5;
  // Scale change per unit of action: frequency_scale = 1 + scale_action_gain * action[1] (and the
  // same for the amplitude). 0.1 keeps PPO's initial exploration (std 1 per action) near Table
  // 3.1's gait; why not 1: docs/results/snake-ppo.md.
  double scale_action_gain = 0.1;
};

// The vision sensor in the head (seed 002 §4.1.3), rendered by a ray caster: one ray per pixel
// centre against the ground plane and the target sphere; nothing is drawn beyond far_clip_m
// (depth along the optical axis), where the sky colour shows. Image: CV_8UC3 in OpenCV's BGR
// channel order. With the default level camera at 0.1 m the horizon lies between rows 15 and 16.
struct SnakeCameraConfig {
  int width = 32;
  int height = 32;
  double hfov_deg = 90.0;       // square pixels: the vertical fov follows from width/height
  double far_clip_m = 15.0;
  double forward_m = 0.175;     // mount ahead of the head link's centre (its front face)
  double up_m = 0.025;          // mount above the head link's centre (0.1 m above the ground)
  double pitch_deg = 0.0;       // positive looks down
  // Colours, RGB.
  std::array<int, 3> ground_rgb{105, 120, 95};  // grey-green
  std::array<int, 3> sky_rgb{120, 170, 230};     // blue
  // Red, shaded by the sphere's normal to 60-100% (snake_camera.cpp).
  std::array<int, 3> target_rgb{230, 25, 20};
};

struct SnakeTargetConfig {
  double radius_m = 0.5;  // "a big, red sphere" resting on the ground (centre at z = radius)
};

// Episode rules (seed 002 §4.1, §5.1). The "minimum distance hold" of §4.1.2 is eq. 5.1's lead
// rule and belongs to the track (TrackConfig::lead_m), since the track generator applies it.
struct SnakeEpisodeConfig {
  int max_steps = 1024;             // truncation; surviving all of them is a success
  double failure_distance_m = 15.0; // head-to-target distance beyond which the episode fails
};

// One piece of a target track. A track is a list of these, so a new track needs no code.
// Every kind advances along the current heading at the track's pace (TrackConfig).
struct TrackSegment {
  enum Kind {
    kStraight,       // length_m straight ahead
    kTurn,           // heading change of angle_deg (+ left, - right); radius_m 0 = sharp corner,
                     // else an arc of that radius
    kCircle,         // arc of radius_m, clockwise or not, for angle_deg degrees (0 = forever)
    kRandomPeriods,  // forward at the pace plus sideways lateral_m_per_step, the sideways sign
                     // alternating after periods of uniformly random length in
                     // [period_min_steps, period_max_steps] steps; first sign random; lasts
                     // length_m forward (0 = forever)
  };
  Kind kind = kStraight;
  double length_m = 0.0;
  double angle_deg = 0.0;
  double radius_m = 0.0;
  bool clockwise = false;           // kCircle only
  double lateral_m_per_step = 0.05; // kRandomPeriods only
  int period_min_steps = 30;        // kRandomPeriods only
  int period_max_steps = 210;       // kRandomPeriods only
};

struct TrackConfig {
  std::string name = "custom";
  double start_x_m = 6.0;          // "placed 6 meters away from the head on the x-axis"
  double start_y_m = 0.0;
  double start_heading_deg = 0.0;  // +x: straight away from the snake
  double pace_m_per_step = 0.08;   // forward pace along the path (1.6 m/s at 50 ms steps)
  // Eq. 5.1 generalised to any heading: each step the target advances along its path by
  // max(pace, (head - target) . heading + lead_m), so it never lets the head within lead_m
  // ahead-distance of it ("holds the minimum distance"). <= 0 disables the rule.
  double lead_m = 4.0;
  // Episode ends (terminated, success) once the target's x falls below this (seed 002 §5.2:
  // "14 meters left to its initial position on the x-axis"); nullopt: no such finish.
  std::optional<double> finish_below_x_m;
  std::vector<TrackSegment> segments;  // after the last (bounded) one: straight on forever
};

// §5.1: 8 m straight, then random monotonic periods of [30, 210] steps at 0.05 m/step sideways,
// forward at eq. 5.1's pace.
TrackConfig TrainingTrack();
// §5.2: 8 m straight, a sharp 90 degree right turn, then a clockwise circle of radius 40 m
// (centre 40 m behind the turn point on the x axis); finished once the target's x < start - 14 m.
TrackConfig EvaluationTrack();

struct SnakeScenarioConfig {
  std::string name = "snake/train";
  SnakeControlMode mode = SnakeControlMode::kIndirect;
  SnakeRobotConfig robot;
  SlitheringGaitConfig gait;
  SnakeCameraConfig camera;
  SnakeTargetConfig target;
  SnakeEpisodeConfig episode;
  TrackConfig track = TrainingTrack();
};

// Names accepted as scenario names: {"snake/train", "snake/eval"}.
const std::vector<std::string>& KnownSnakeScenarios();
// Defaults for a named scenario and control mode; throws core::UsageError listing the known
// names otherwise.
SnakeScenarioConfig DefaultSnakeScenario(const std::string& name,
                                         SnakeControlMode mode = SnakeControlMode::kIndirect);
// Action size of a control mode: 8 (for 9 links), 1 or 3.
int SnakeActionSize(SnakeControlMode mode, const SnakeRobotConfig& robot);

}  // namespace pursuit::sim
