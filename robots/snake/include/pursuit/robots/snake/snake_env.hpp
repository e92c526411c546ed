#pragma once
// The planar wheeled snake world of seed 002 in ODE: 9 box links on a plane with anisotropic
// friction standing in for the passive wheels, 8 yaw hinges with position servos, a 32x32 RGB
// vision sensor in the head (ray cast), and a red sphere target walking a track.
//
// One control step (50 ms): the action is decoded per control mode (snake_config.hpp,
// SnakeControlMode); then 4 physics steps of 12.5 ms, each with the servo targets (for the
// indirect modes the gait of eqs. 3.1-3.3 is evaluated at every physics step); then the reward;
// then the target advances (eq. 5.1 against the new head position); then the image is rendered.
//
// Action: kDirect 8 joint targets (rad, clipped to +-90 deg); kIndirect [b] (clipped to
// [-10, 10]); kIndirectPlus [b, frequency scale - 1, amplitude scale - 1] (each scale clipped to
// its range; offsets from 1 so that an all-zero action is Table 3.1's gait, where a fresh
// Gaussian policy starts).
// Wrong size or a non-finite value throws std::invalid_argument.
// Image: CV_8UC3, BGR channel order, 32x32 (SnakeCameraConfig).
// Proprioception (17 values for 8 joints): joint angles (rad, joint 0 nearest the head), the
// commanded joint targets of the last physics step (rad), head speed (m/s, horizontal).
// Reward: one term "distance_decrease" = d_i - d_{i+1}, the head-to-target distance before the
// step minus after it, both to the target's position before it moves (seed 002 eq. 4.4).
// Terminated (failure) when the head-to-target distance exceeds 15 m after the target moved;
// terminated with success when the track's finish is reached; truncated with success after
// 1024 steps.
// Ground truth: head_x_m, head_y_m, target_x_m, target_y_m, distance_m, heading_rad (head link
// yaw, CCW from +x), target_bearing_rad (target direction relative to the head's heading, + is
// left), head_speed_mps; then every link's centre on the ground plane, head first:
// link_0_x_m, link_0_y_m, ..., link_<links-1>_x_m, link_<links-1>_y_m (link_8_* for the default
// 9 links; link 0 is the head, so link_0_* equal head_*; neighbours are about link_length_m
// apart). All positions in the world frame of snake_config.hpp (the snake starts along +x, head
// at the origin; y left), metres.

#include <memory>

#include "pursuit/sim/env.hpp"
#include "pursuit/robots/snake/snake_config.hpp"

namespace pursuit::sim {

class SnakeEnv final : public Env {
 public:
  explicit SnakeEnv(SnakeScenarioConfig config);
  ~SnakeEnv() override;
  SnakeEnv(const SnakeEnv&) = delete;
  SnakeEnv& operator=(const SnakeEnv&) = delete;

  void Reset(uint64_t seed) override;
  StepOutcome Step(std::span<const double> action) override;
  const SensorReading& Reading() const override;
  NamedValues GroundTruth() const override;
  int ActionSize() const override;
  int MaxSteps() const override;
  double ControlPeriod() const override;

  const SnakeScenarioConfig& Config() const;
  int Joints() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pursuit::sim
