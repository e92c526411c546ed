#pragma once
// Configuration of the active vision head world (seed 000: HyDrA right verge axis at 15 Hz).
// Plain structs with documented defaults; YAML is mapped onto them in
// services/common/src/experiment_config.cpp.
//
// World frame: y up, the camera's verge axis is the vertical line through the origin, joint angle
// 0 looks along +z, positive joint angle turns the camera towards +x (the image's right side).

#include <string>
#include <vector>

namespace pursuit::sim {

struct HeadCameraConfig {
  int width = 160;               // pixels
  int height = 120;              // pixels
  double hfov_deg = 50.0;        // horizontal field of view
  double noise_std = 6.0;        // grey levels of additive Gaussian noise per pixel
};

struct HeadJointConfig {
  double max_velocity = 2.0;       // rad/s, commands are clipped to +-this
  double max_acceleration = 15.0;  // rad/s^2, ramp limit applied by the joint's servo
  double lower_limit = -0.7;       // rad, mechanical stop
  double upper_limit = 0.7;        // rad, mechanical stop
  // Within this distance of a stop the servo's velocity ceiling falls linearly to 20% of
  // max_velocity ("the joint behaves differently at the extremes of its range").
  double slow_zone = 0.15;         // rad
  double max_torque = 4.0;         // N m available to the velocity servo
};

enum class HeadTargetKind { kSwing, kStatic };

// A weight on a string (seed 000 eq. (1) footnote: l = 1.6 m, camera-to-target d = 0.64 m),
// swinging in the plane z = distance_m, released from rest at a random amplitude.
struct PendulumConfig {
  double length_m = 1.6;
  double distance_m = 0.64;   // camera to the pendulum's plane
  double anchor_x_m = 0.0;    // anchor's sideways offset
  double anchor_y_m = 1.6;    // anchor height: the weight hangs at camera height by default
  double amplitude_min_deg = 4.0;   // release angle of the string, drawn uniformly
  double amplitude_max_deg = 8.0;
  double linear_damping = 0.0002;  // ODE per-step velocity damping (120 steps/s): a slow decay, like air drag
};

// A hand-held target that jumps between positions and holds each for hold_s.
struct HandTargetConfig {
  double distance_m = 0.64;
  std::vector<double> bearings_deg{-10.0, 8.0, -4.0, 10.0, -8.0, 3.0};  // positions; any jump
                                                                     // stays inside the view
  bool shuffle = true;       // visit the bearings in a random order per episode
  double hold_s = 2.5;       // time at each position
  double height_m = 0.0;     // y of the target
};

// Textured backing board behind the targets; fixed targets can be printed on it.
struct BoardConfig {
  double distance_m = 1.4;                    // plane z = distance_m
  double texture_contrast = 40.0;             // grey-level std of the random texture
  std::vector<double> target_bearings_deg{};  // fixed bullseyes on the board (none by default)
};

// Reward terms of seed 000 Fig. 4, each a weighted negative magnitude:
//   smooth joint motion  -w_smooth   * |theta_dot - theta_dot'|        (rad/s)
//   movement to target   -w_position * |x|  / (width/2)                (x: true pixel error)
//   keep target still    -w_velocity * |dx| / (width/2)                (dx: pixels per frame)
struct HeadRewardWeights {
  double smooth_joint = 0.1;
  double position = 1.0;
  double target_velocity = 0.3;
};

struct HeadScenarioConfig {
  std::string name = "head/swing";
  HeadTargetKind target = HeadTargetKind::kSwing;
  double control_hz = 15.0;
  int physics_substeps = 8;     // ODE steps per control step
  double episode_s = 12.0;      // episode length (truncation)
  // Sensing/actuation delay: a command reaches the servo this many control steps after it was
  // sent (the lag the real head has; lock-step simulation has none unless this is set).
  int action_delay_steps = 0;
  double target_radius_m = 0.03;  // bullseye radius: 16 px wide at 0.64 m, the size of perception's template
  HeadCameraConfig camera;
  HeadJointConfig joint;
  PendulumConfig pendulum;
  HandTargetConfig hand;
  BoardConfig board;
  HeadRewardWeights reward;
};

// Names accepted as scenario names: {"head/static", "head/swing"}.
const std::vector<std::string>& KnownHeadScenarios();
// Defaults for a named scenario; throws core::UsageError listing the known names otherwise.
HeadScenarioConfig DefaultHeadScenario(const std::string& name);

}  // namespace pursuit::sim
