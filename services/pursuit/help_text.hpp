#pragma once
// --help texts that list robots, scenarios, policies and probes: read from the registries, so
// a new robot or learner shows up without editing the CLI.

#include <string>

namespace pursuit::cli {

// "built-in controller (<each robot's baselines> for the <robot>; <learners> = untrained) or
// checkpoint path"
std::string PolicyHelp();
// "scenario name (<every registered robot's scenarios>)"
std::string ScenarioHelp();
// "<each robot's probes> (on <its probe scenario>)"
std::string ProbeHelp();

}  // namespace pursuit::cli
