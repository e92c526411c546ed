#pragma once
// The mobile robot of seed 001 (a Nomad 200 with a forward-down colour camera) and its office
// worlds: every parameter with its unit and default. The seed gives the robot and the task, not
// these numbers; where a value is ours, the comment says why (docs/results/mobile.md has the
// study behind the ones that matter).
//
// Frames: world x, y on the floor (z up), yaw counter-clockwise from +x. The robot's x axis is
// forward. Image: pixel (0, 0) top-left, u right, v down.

#include <string>
#include <vector>

namespace pursuit::sim {

// Synchro drive: forward-backward translation and rotation, never sideways.
struct MobileDriveConfig {
  double radius_m = 0.26;            // Nomad 200 body (0.53 m across)
  double mass_kg = 60.0;
  double max_translation_mps = 0.4;  // |T| bound of the action (the Nomad reaches 0.6)
  double max_rotation_radps = 0.8;   // |R| bound (about 45 deg/s)
  // Acceleration limits: the seed's "restricted acceleration available", which made consecutive
  // states nearly equal unless the measured velocities are in the state (§4).
  double max_translation_accel = 0.4;  // m/s^2
  double max_rotation_accel = 1.2;     // rad/s^2
  double drive_force_n = 600.0;       // what the wheels push with before slipping
  double drive_torque_nm = 150.0;
};

// Colour camera on the robot, pointing forward and down; misalignment turns it on its mount.
struct MobileCameraConfig {
  int width = 112;   // 2 x 7 grid cells of 8 px after the grid's 2x downsampling
  int height = 80;   // 2 x 5 cells
  double hfov_deg = 60.0;
  double height_m = 0.9;      // above the floor
  double forward_m = 0.15;    // ahead of the robot's centre
  double pitch_deg = 38.0;    // below the horizontal
  double yaw_offset_deg = 0.0;   // misalignment: turned left (+) on its mount
  double roll_offset_deg = 0.0;  // misalignment: rolled clockwise (+) as seen from behind
  double noise_std = 2.0;        // Gaussian pixel noise, grey levels
};

// The infra-red ring: short-range rays with gaps between them; never in a learner's state, only
// the veto reads it.
struct IrRingConfig {
  int beams = 16;
  double range_m = 0.35;     // beyond the body's surface
  double height_m = 0.25;    // above the floor (low objects under it are not seen)
  double veto_distance_m = 0.12;  // a reading nearer than this in the direction of motion vetoes
  double veto_rotation_radps = 0.5;  // the hard-wired replacement turns away at this rate
};

// An office generated from `seed`: a rectangular room with partition walls, pillars (some the
// infra-red ring cannot see), a plant pot, and small objects of interest on the carpet.
struct OfficeLayoutConfig {
  unsigned long seed = 1;
  double width_m = 10.0;   // along x
  double depth_m = 8.0;    // along y
  int partitions = 2;      // interior wall segments, each with a gap to pass through
  double wall_height_m = 1.2;
  double wall_thickness_m = 0.1;
  int pillars = 4;
  int ir_invisible_pillars = 1;  // dark pillars the infra-red ring does not see (seed: Fig. 5)
  double pillar_radius_m = 0.15;
  bool plant_pot = true;
  int objects = 4;               // "interesting" objects on the carpet (targets)
  double object_radius_m = 0.06;
  double object_height_m = 0.08;
  // Lighting varies along the corridors: brightness factor between these, with this period in x.
  double light_min = 0.85;
  double light_max = 1.05;
  double light_period_m = 6.0;
  // Colours (BGR, 0-255). Walls are close to the carpet, which the seed found hard (§4): as lit,
  // a wall differs from the carpet by 20-70 grey levels with the lighting, the carpet from
  // itself by about 8.
  std::vector<double> carpet_bgr{150, 120, 110};
  double carpet_texture = 8.0;   // amplitude of the carpet's texture, grey levels
  std::vector<double> wall_bgr{230, 225, 225};
  std::vector<double> pillar_bgr{200, 200, 200};
  std::vector<double> pot_bgr{40, 70, 150};
  std::vector<double> object_bgr{30, 140, 240};
};

// Table 1 (wandering) and Table 2 (servoing), each term's weight.
struct MobileRewardWeights {
  // Wandering: -sum(C * row) + t - [(T - t)^2 + (R - r)^2], velocities in units of their bounds.
  double carpet = 1.0;
  double forward = 1.0;
  double smooth = 0.5;
  // Servoing: -x^2 - y^2 (pixel error in image half-sizes), -T^2 - R^2, smooth as above.
  double position = 1.0;
  double energy = 0.1;
  double servo_smooth = 0.2;
  // An episode of simulation ends when the target leaves the view; the robot must not gain by
  // it, so that step pays this. It must outweigh what staying costs: the worst servo step pays
  // about -3, which over a 10-step horizon (gamma 0.9) is about -30 (with 10, Q-learning learned
  // to lose the target within 13 steps on average).
  double lost = 30.0;
};

enum class MobileTask { kWander, kServo, kForage };

struct MobileScenarioConfig {
  std::string name;  // mobile/wander, mobile/servo, mobile/forage
  MobileTask task = MobileTask::kWander;
  double control_hz = 10.0;  // the seed: 15,637 actions in 25 minutes
  int physics_substeps = 10;
  double episode_s = 60.0;
  double trace_smoothing = 0.8;  // ts <- s ts + (1 - s) T (Table 1's smoothed traces)
  MobileDriveConfig drive;
  MobileCameraConfig camera;
  IrRingConfig ir;
  OfficeLayoutConfig layout;
  MobileRewardWeights reward;
  // Servoing: where the target should come to rest in the image, and what "reached" means.
  // The goal position is an image position (the seed servos in image space): the centre column,
  // at this fraction of the height from the top (with the default camera, 0.8 m ahead).
  double goal_row_frac = 0.7;
  double goal_tolerance_px = 8.0; // |x| and |y| within this (full-resolution pixels)
  int goal_hold_steps = 5;        // ... for this many consecutive steps
  // Servoing start: the target anywhere in view, this far inside the image's border (rows below
  // the goal's are nearer than the goal position).
  double target_margin_px = 6.0;
  // A fixed target position [u, v] in the first frame instead of a random one (empty: random).
  std::vector<double> target_px;
};

}  // namespace pursuit::sim
