#pragma once
// Seed 001's hard-wired behaviours (from Cheng and Zelinsky [6]), the baselines the learned ones
// are measured against. Both read mobile_observation.hpp's vector; they compute T in m/s and R
// in rad/s and answer them as fractions of the drive's bounds, the env's action units.
//
//   hardwired-wander  moves in the direction of the longest uninterrupted strip of carpet (cells
//                     from the bottom row up in one grid column), rotates where there is none;
//   hardwired-servo   back-projects the tracked target through a calibrated model of the camera
//                     (height, pitch, focal length, assumed aligned) to a floor distance and
//                     bearing, and drives both to the goal's (PD control, no
//                     integral: see mobile_controllers.cpp); still when nothing
//                     is tracked;
//   hardwired         target pursuit dominates wandering: servo while tracking, wander otherwise.

#include <memory>
#include <string>

#include "pursuit/learn/policy.hpp"
#include "pursuit/robots/mobile/carpet_grid.hpp"
#include "pursuit/robots/mobile/mobile_config.hpp"

namespace pursuit::learn {

struct MobileControllerConfig {
  double max_translation_mps = 0.4;
  double max_rotation_radps = 0.8;
  double control_period_s = 0.1;
  double carpet_threshold = perception::CarpetGridConfig{}.carpet_threshold;
  // The servo's calibration: the nominal camera (no misalignment) and the goal position.
  sim::MobileCameraConfig camera;
  double goal_row_frac = 0.7;
  double kp_distance = 1.2;   // (m/s) per m of distance error
  double kd_distance = 0.1;
  double kp_bearing = 2.0;    // (rad/s) per rad of bearing error
  double kd_bearing = 0.15;
};

std::unique_ptr<Policy> MakeHardwiredWander(const MobileControllerConfig& config);
std::unique_ptr<Policy> MakeHardwiredServo(const MobileControllerConfig& config);
std::unique_ptr<Policy> MakeHardwired(const MobileControllerConfig& config);

}  // namespace pursuit::learn
