#include "help_text.hpp"

#include "pursuit/core/errors.hpp"
#include "pursuit/learn/learners.hpp"
#include "pursuit/robots/registry.hpp"

namespace pursuit::cli {

std::string PolicyHelp() {
  std::string text = "built-in controller (";
  for (const auto& robot : robots::Robots().All()) {
    text += core::JoinNames(robot->Baselines()) + " for the " + robot->Name() + "; ";
  }
  return text + core::JoinNames(learn::LearnerNames()) + " = untrained) or checkpoint path";
}

std::string ScenarioHelp() {
  return "scenario name (" + core::JoinNames(robots::Robots().Scenarios()) + ")";
}

std::string ProbeHelp() {
  std::string text;
  for (const auto& robot : robots::Robots().All()) {
    if (robot->Probes().empty()) continue;
    if (!text.empty()) text += "; ";
    text += core::JoinNames(robot->Probes()) + " (on " + robot->ProbeScenario() + ")";
  }
  return text;
}

}  // namespace pursuit::cli
