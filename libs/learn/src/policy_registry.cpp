#include "pursuit/learn/policy_registry.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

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

std::unique_ptr<Policy> LoadPolicy(const std::string& spec, const PolicyOptions& options,
                                   int observation_size, int action_size) {
  for (const auto& name : BuiltInPolicies()) {
    if (name == spec) return MakePolicy(spec, options);
  }
  if (!std::filesystem::is_regular_file(spec)) {
    throw core::UsageError("policy '" + spec +
                           "' is neither a built-in controller (known: " +
                           core::JoinNames(BuiltInPolicies()) +
                           ") nor an existing checkpoint file");
  }
  std::ifstream in(spec, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const std::string data = bytes.str();
  if (data.rfind(std::string(kWfnnMagic), 0) != 0) {
    const std::string kind = data.rfind("PURSPPO", 0) == 0 ? "a ppo checkpoint"
                                                           : "not a Pursuit checkpoint";
    throw core::UsageError("checkpoint " + spec + ": " + kind +
                           "; this scenario needs a wfnn checkpoint or a built-in controller");
  }
  try {
    auto learner = WfnnLearner::Deserialize(data);
    learner->CheckCompatible(observation_size, action_size);
    learner->SetExploration(false);
    return learner;
  } catch (const std::invalid_argument& e) {
    throw core::UsageError("checkpoint " + spec + ": " + e.what());
  }
}

}  // namespace pursuit::learn
