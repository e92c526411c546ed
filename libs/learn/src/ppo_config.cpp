#include "pursuit/learn/ppo_config.hpp"

#include <algorithm>
#include <cmath>

namespace pursuit::learn {

std::vector<std::string> ValidatePpoConfig(const PpoConfig& c) {
  std::vector<std::string> problems;
  auto need = [&](bool ok, const std::string& message) {
    if (!ok) problems.push_back("ppo." + message);
  };
  need(c.observation_size > 0, "observation_size must be > 0");
  need(c.action_size > 0, "action_size must be > 0");
  need(!c.hidden_sizes.empty(), "hidden_sizes must list at least one layer");
  for (int h : c.hidden_sizes) {
    need(h > 0, "hidden_sizes entries must be > 0, got " + std::to_string(h));
  }
  need(static_cast<int>(c.action_low.size()) == c.action_size,
       "action_low must have action_size (" + std::to_string(c.action_size) + ") entries, has " +
           std::to_string(c.action_low.size()));
  need(static_cast<int>(c.action_high.size()) == c.action_size,
       "action_high must have action_size (" + std::to_string(c.action_size) + ") entries, has " +
           std::to_string(c.action_high.size()));
  for (size_t i = 0; i < std::min(c.action_low.size(), c.action_high.size()); ++i) {
    need(c.action_low[i] <= c.action_high[i],
         "action_low[" + std::to_string(i) + "] must be <= action_high[" + std::to_string(i) + "]");
  }
  need(c.timesteps_per_batch > 0, "timesteps_per_batch must be > 0");
  need(c.clip_param > 0.0 && c.clip_param < 1.0, "clip_param must be in (0, 1)");
  need(c.entropy_coeff >= 0.0, "entropy_coeff must be >= 0");
  need(c.optim_epochs > 0, "optim_epochs must be > 0");
  need(c.optim_stepsize > 0.0, "optim_stepsize must be > 0");
  need(c.optim_batch_size > 0, "optim_batch_size must be > 0");
  need(c.gamma >= 0.0 && c.gamma <= 1.0, "gamma must be in [0, 1]");
  need(c.lambda >= 0.0 && c.lambda <= 1.0, "lambda must be in [0, 1]");
  need(c.schedule == PpoSchedule::kConstant || c.schedule == PpoSchedule::kLinear,
       "schedule must be constant or linear");
  need(c.total_timesteps > 0, "total_timesteps must be > 0");
  need(c.adam.beta1 >= 0.0 && c.adam.beta1 < 1.0, "adam.beta1 must be in [0, 1)");
  need(c.adam.beta2 >= 0.0 && c.adam.beta2 < 1.0, "adam.beta2 must be in [0, 1)");
  need(c.adam.epsilon > 0.0, "adam.epsilon must be > 0");
  need(c.normalizer.epsilon > 0.0, "normalizer.epsilon must be > 0");
  need(c.normalizer.min_variance > 0.0, "normalizer.min_variance must be > 0");
  need(c.normalizer.clip > 0.0, "normalizer.clip must be > 0");
  return problems;
}

double PpoScheduleMultiplier(PpoSchedule schedule, int64_t timesteps_so_far,
                             int64_t total_timesteps) {
  if (schedule == PpoSchedule::kConstant) return 1.0;
  const double frac = static_cast<double>(timesteps_so_far) /
                      static_cast<double>(std::max<int64_t>(total_timesteps, 1));
  return std::max(1.0 - frac, 0.0);
}

}  // namespace pursuit::learn
