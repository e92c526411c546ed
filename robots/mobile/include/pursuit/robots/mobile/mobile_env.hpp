#pragma once
// The mobile robot in an office (seed 001), in ODE, rendered with the forward-down colour camera.
//
// Action (2 values): target translational velocity T and rotational velocity R, each as a
// fraction of the drive's bound (max_translation_mps, max_rotation_radps), clipped to [-1, 1].
// In these units one exploration noise fits both (seed 001's per-dimension noise) and the reward
// tables' velocity terms are unit-free. The infra-red veto may replace the action
// (mobile_veto.hpp); StepOutcome::executed_action then reports the executed one.
// Proprioception (4 values): t, r (encoders) and the smoothed traces ts, rs of the executed
// actions, each in units of its action bound.
// Reward: Table 1 (mobile/wander), Table 2 (mobile/servo; the target's true pixel position), and
// in mobile/forage Table 2 while an object is in view, Table 1 otherwise (mobile_rewards.hpp).
// The env computes the carpet grid of its own frames with the perception code.
// Ground truth: x_m, y_m, yaw_rad, vetoed, collided (a new contact this step), distance_m (this
// step), in_view, target_x, target_y (true, half-sizes), at_goal, reached (objects so far),
// ir_min_m.

#include <memory>
#include <vector>

#include "pursuit/robots/mobile/mobile_config.hpp"
#include "pursuit/sim/env.hpp"

namespace pursuit::sim {

class MobileEnv final : public Env {
 public:
  // Throws core::ConfigError listing every problem of `config` (and a layout that cannot be
  // built, a world with no carpet in view, a fixed target outside the image).
  explicit MobileEnv(MobileScenarioConfig config);
  ~MobileEnv() override;
  MobileEnv(const MobileEnv&) = delete;
  MobileEnv& operator=(const MobileEnv&) = delete;

  void Reset(uint64_t seed) override;
  StepOutcome Step(std::span<const double> action) override;
  const SensorReading& Reading() const override;
  NamedValues GroundTruth() const override;
  int ActionSize() const override { return 2; }
  int MaxSteps() const override;
  double ControlPeriod() const override;

  const MobileScenarioConfig& Config() const;
  // The office's obstacles as (kind, x, y, size...) for path plots: walls as x0 y0 x1 y1,
  // columns and objects as x y radius. Kinds: "wall", "pillar", "dark_pillar", "pot", "object".
  struct Outline {
    std::string kind;
    std::vector<double> values;
  };
  std::vector<Outline> Outlines() const;
  // Collisions since Reset.
  int Collisions() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pursuit::sim
