#pragma once
// --help texts that list robots, scenarios, policies and probes: read from the registries, so
// a new robot or learner shows up without editing the CLI.

#include <string>

namespace pursuit::cli {

// "tpm, proportional (head); gait-steer (snake); wfnn, ppo (learners, untrained) or a
// checkpoint path"
std::string PolicyHelp();
// "head/static, head/swing, snake/train, snake/eval"
std::string ScenarioHelp();
// "joint-position, target-position (head/swing)"
std::string ProbeHelp();

}  // namespace pursuit::cli
