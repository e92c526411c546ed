#pragma once
// Hand-coded active-head controllers, the baselines of seed 000.
// Observation (4 values): joint angle theta (rad), joint velocity theta_dot (rad/s, last command),
// target pixel error x (px, + right), target pixel velocity dx (px/s), plus a visibility flag as
// a 5th value (1 visible, 0 not). Action: desired joint velocity (rad/s).
// Both controllers know the camera's focal length in pixels (a calibration the learner does not
// need) to turn pixel errors into angles.

#include "pursuit/learn/policy.hpp"

namespace pursuit::learn {

inline constexpr int kHeadObservationSize = 5;

struct HeadControllerConfig {
  double focal_px = 171.6;       // default camera: 160 px wide, 50 degree field of view
  double control_period_s = 1.0 / 15.0;
  double max_velocity = 2.0;     // rad/s ceiling
};

// Trapezoidal profile motion (HyDrA's TPM): fixed acceleration to a ceiling velocity, coast, and
// a symmetric deceleration that brings the joint to rest at the target. Re-planned every step
// from the current error, so it also follows a moving target (with lag: it does not use dx).
struct TpmConfig {
  HeadControllerConfig head;
  double acceleration = 8.0;     // rad/s^2, both for speeding up and slowing down
  double ceiling_velocity = 1.5; // rad/s coast velocity
  double deadband_rad = 0.004;   // no motion below this error
};

class TpmController final : public Policy {
 public:
  explicit TpmController(TpmConfig config = {}) : config_(config) {}
  std::string Name() const override { return "tpm"; }
  int ObservationSize() const override { return kHeadObservationSize; }
  int ActionSize() const override { return 1; }
  Matrix Act(const Matrix& observations) override;

 private:
  TpmConfig config_;
};

// Velocity proportional to the angular error, clipped to the velocity ceiling.
struct ProportionalConfig {
  HeadControllerConfig head;
  double gain = 4.0;  // 1/s: rad/s of command per rad of error
};

class ProportionalController final : public Policy {
 public:
  explicit ProportionalController(ProportionalConfig config = {}) : config_(config) {}
  std::string Name() const override { return "proportional"; }
  int ObservationSize() const override { return kHeadObservationSize; }
  int ActionSize() const override { return 1; }
  Matrix Act(const Matrix& observations) override;

 private:
  ProportionalConfig config_;
};

}  // namespace pursuit::learn
