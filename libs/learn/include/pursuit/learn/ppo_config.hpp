#pragma once
// Configuration of the PPO learner. Defaults are Table 5.1 of seed 002 (the Baselines PPO1
// humanoid hyperparameters) with the MlpPolicy of 2 hidden layers of 64 units, for the direct
// agent's 49 observations and 8 joint actions.

#include <cstdint>
#include <string>
#include <vector>

#include "pursuit/learn/adam.hpp"
#include "pursuit/learn/running_mean_std.hpp"

namespace pursuit::learn {

enum class PpoSchedule {
  kConstant,  // multiplier 1 throughout
  kLinear,    // multiplier max(1 - t / total_timesteps, 0), t = timesteps before the update
};

struct PpoConfig {
  int observation_size = 49;                 // seed 002 section 4.1.3
  int action_size = 8;                       // direct agent; indirect: 1 (bias) or 3
  std::vector<int> hidden_sizes = {64, 64};  // MlpPolicy: 2 hidden layers of 64 tanh units
  // Actions are clipped to [action_low, action_high] when applied (Act); the raw Gaussian sample
  // is what log-probs are computed from (as Baselines, where the env clips). One entry per
  // action dimension.
  std::vector<double> action_low = std::vector<double>(8, -1.0);
  std::vector<double> action_high = std::vector<double>(8, 1.0);

  int timesteps_per_batch = 2048;                 // Table 5.1: time steps per actor batch
  double clip_param = 0.2;                        // Table 5.1: clipping parameter epsilon
  double entropy_coeff = 0.0;                     // Table 5.1: entropy coefficient
  int optim_epochs = 10;                          // Table 5.1: optimisation epochs
  double optim_stepsize = 3e-4;                   // Table 5.1: optimisation step size (Adam)
  int optim_batch_size = 64;                      // Table 5.1: optimisation (mini)batch size
  double gamma = 0.99;                            // Table 5.1: discount factor
  double lambda = 0.95;                           // Table 5.1: GAE lambda ("advantage estimation")
  PpoSchedule schedule = PpoSchedule::kLinear;    // Table 5.1: schedule (clip and step size)
  int64_t total_timesteps = int64_t{550} * 2048;  // 550 iterations (section 5.3)
  uint64_t seed = 0;  // initialisation, exploration noise and minibatch shuffling

  AdamConfig adam;                  // beta1 0.9, beta2 0.999, epsilon 1e-8 (MpiAdam)
  RunningMeanStdConfig normalizer;  // Baselines: prior 1e-2, variance floor 1e-2, clip 5
};

// Every problem with `config`, each naming the field and the accepted values; empty when valid.
std::vector<std::string> ValidatePpoConfig(const PpoConfig& config);

// Learning-rate / clip multiplier after `timesteps_so_far` of `total_timesteps`.
double PpoScheduleMultiplier(PpoSchedule schedule, int64_t timesteps_so_far,
                             int64_t total_timesteps);

}  // namespace pursuit::learn
