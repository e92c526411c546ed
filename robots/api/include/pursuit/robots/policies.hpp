#pragma once
// Policies by name for a scenario: `--policy tpm`, an experiment's `behaviour: wfnn`, or the path
// of a checkpoint. Baselines come from the scenario's robot, learners from libs/learn's registry.
// A policy that cannot act in the scenario is refused with an error naming both.

#include <memory>
#include <string>
#include <vector>

#include "pursuit/learn/learners.hpp"
#include "pursuit/learn/policy.hpp"
#include "pursuit/robots/registry.hpp"

namespace pursuit::robots {

// Every robot's baselines and every learner, sorted.
std::vector<std::string> KnownPolicies(const RobotRegistry& registry);

// What a learner needs to know of a scenario: observation size, action bounds, control period.
learn::LearnerSpec LearnerSpecOf(const Scenario& scenario);

// `spec` calibrated for `scenario`: a baseline of the scenario's robot, an untrained learner,
// or a checkpoint file loaded frozen (exploration off). Throws core::UsageError for an unknown
// name, a baseline of another robot, a learner or checkpoint that cannot act here, or a file
// that is not a checkpoint.
std::unique_ptr<learn::Policy> MakePolicy(const std::string& spec, const Scenario& scenario,
                                          const RobotRegistry& registry);

}  // namespace pursuit::robots
