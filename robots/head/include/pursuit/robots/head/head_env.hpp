#pragma once
// The active vision head world in ODE: one hinge (verge axis) with a velocity servo, a camera on
// it, a pendulum or hand-held target in front of a textured board, rendered with OpenCV.
//
// Action (1 value): desired joint angular velocity theta_dot' in rad/s.
// Proprioception (2 values): joint angle theta (rad), joint velocity theta_dot (rad/s), which, as
// on HyDrA, is a copy of the last velocity command sent, not a measurement.
// Ground truth: target_bearing_rad (world bearing of the target seen from the verge axis),
// joint_angle_rad, target_x_px (true pixel error to the image centre, + is right),
// target_dx_px (change of target_x_px over the last frame), in_view (1 or 0).

#include <memory>

#include "pursuit/sim/env.hpp"
#include "pursuit/robots/head/head_config.hpp"

namespace pursuit::sim {

class HeadEnv final : public Env {
 public:
  explicit HeadEnv(HeadScenarioConfig config);
  ~HeadEnv() override;
  HeadEnv(const HeadEnv&) = delete;
  HeadEnv& operator=(const HeadEnv&) = delete;

  void Reset(uint64_t seed) override;
  StepOutcome Step(std::span<const double> action) override;
  const SensorReading& Reading() const override;
  NamedValues GroundTruth() const override;
  int ActionSize() const override { return 1; }
  int MaxSteps() const override;
  double ControlPeriod() const override;

  const HeadScenarioConfig& Config() const;
  // Camera focal length in pixels (for hand-coded controllers' pixel-to-angle gain).
  double FocalLengthPx() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pursuit::sim
