#include "pursuit/learn/policy_registry.hpp"

#include "pursuit/core/errors.hpp"

namespace pursuit::learn {

const std::vector<std::string>& BuiltInPolicies() {
  static const std::vector<std::string> kNames{"proportional", "tpm"};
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
  throw core::UsageError("unknown policy '" + name +
                         "'; known policies: " + core::JoinNames(BuiltInPolicies()));
}

}  // namespace pursuit::learn
