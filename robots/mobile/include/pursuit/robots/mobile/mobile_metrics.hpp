#pragma once
// Seed 001's measures, per episode and over an evaluation request's episodes and repeats:
//   wandering: distance per minute, collisions and vetoes per minute, smoothness (mean change of
//              the executed action between steps, |dT| + |dR| in fractions of the bounds; lower
//              is smoother);
//   servoing:  success (the target held within goal_tolerance_px of the goal position for
//              goal_hold_steps) and the time to the goal of the successful episodes;
//   foraging:  objects reached per minute.
// success_mean/success_std over repeats as every robot reports them (eval/success.hpp).

#include <nlohmann/json.hpp>

#include <vector>

#include "pursuit/coord/transition_assembler.hpp"

namespace pursuit::eval {

struct MobileEpisodeResult {
  bool success = false;
  double minutes = 0.0;
  double distance_m = 0.0;
  int collisions = 0;
  int vetoes = 0;
  double smoothness = 0.0;     // mean |a_t - a_{t-1}| (both values, normalised), per step
  double time_to_goal_s = -1;  // first step at the goal (held), -1 when never
  int reached = 0;             // forage
  double total_reward = 0.0;
};

// `dt`: the control period. Actions are fractions of the drive's bounds (mobile_env.hpp).
MobileEpisodeResult MobileResultOf(const coord::CompletedEpisode& episode, double dt);

// Keys: success_mean, success_std, episodes, repeats, mean_return, distance_per_min,
// collisions_per_min, vetoes_per_min, smoothness, time_to_goal_s (mean over the successful
// episodes; null when none), reached_per_min.
nlohmann::json SummariseMobile(const std::vector<std::vector<MobileEpisodeResult>>& per_repeat);

}  // namespace pursuit::eval
