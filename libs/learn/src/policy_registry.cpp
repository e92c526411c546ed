#include "pursuit/learn/policy_registry.hpp"

#include "pursuit/core/errors.hpp"
#include "pursuit/learn/wfnn.hpp"

namespace pursuit::learn {

const std::vector<std::string>& BuiltInPolicies() {
  static const std::vector<std::string> kNames{"proportional", "tpm", "wfnn"};
  return kNames;
}

std::unique_ptr<Policy> MakePolicy(const std::string& name, const PolicyOptions& options) {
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

}  // namespace pursuit::learn
