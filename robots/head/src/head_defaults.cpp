#include <string>
#include <vector>

#include "pursuit/core/errors.hpp"
#include "pursuit/robots/head/head_config.hpp"

namespace pursuit::sim {

const std::vector<std::string>& KnownHeadScenarios() {
  static const std::vector<std::string> kNames{"head/static", "head/swing"};
  return kNames;
}

HeadScenarioConfig DefaultHeadScenario(const std::string& name) {
  HeadScenarioConfig config;
  config.name = name;
  if (name == "head/swing") {
    config.target = HeadTargetKind::kSwing;
  } else if (name == "head/static") {
    config.target = HeadTargetKind::kStatic;
  } else {
    throw core::UsageError("unknown scenario '" + name +
                           "'; known scenarios: " + core::JoinNames(KnownHeadScenarios()));
  }
  return config;
}

}  // namespace pursuit::sim
