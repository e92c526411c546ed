#include "pursuit/learn/policy_registry.hpp"

#include <filesystem>

#include "pursuit/core/errors.hpp"
#include "pursuit/learn/learners.hpp"
#include "pursuit/learn/ppo_learner.hpp"
#include "pursuit/learn/wfnn.hpp"

namespace pursuit::learn {

const std::vector<std::string>& BuiltInPolicies() {
  static const std::vector<std::string> kNames{"gait-steer", "ppo", "proportional", "tpm", "wfnn"};
  return kNames;
}

std::unique_ptr<Policy> MakePolicy(const std::string& name, const PolicyOptions& options) {
  if (name == "gait-steer") return std::make_unique<GaitSteerController>(options.snake);
  if (name == "ppo") return std::make_unique<PpoLearner>(options.ppo);
  if (name == "tpm") {
    TpmConfig config;
    config.head = options.head;
    return std::make_unique<TpmController>(config);
  }
  if (name == "proportional") {
    ProportionalConfig config;
    config.head = options.head;
    return std::make_unique<ProportionalController>(config);
  }
  if (name == "wfnn") {
    // An untrained learner with the head defaults, its rate and velocity ceiling from `options`.
    WfnnConfig config;
    config.control_period_s = options.head.control_period_s;
    config.action_low = {-options.head.max_velocity};
    config.action_high = {options.head.max_velocity};
    return std::make_unique<WfnnLearner>(config);
  }
  throw core::UsageError("unknown policy '" + name +
                         "'; known policies: " + core::JoinNames(BuiltInPolicies()));
}

std::unique_ptr<Policy> LoadPolicy(const std::string& spec, const PolicyOptions& options,
                                   int observation_size, int action_size) {
  for (const auto& name : BuiltInPolicies()) {
    if (name == spec) return MakePolicy(spec, options);
  }
  if (!std::filesystem::is_regular_file(spec)) {
    throw core::UsageError("policy '" + spec + "' is neither a built-in controller (known: " +
                           core::JoinNames(BuiltInPolicies()) +
                           ") nor an existing checkpoint file");
  }
  return LoadLearnerCheckpoint(spec, observation_size, action_size);
}

}  // namespace pursuit::learn
