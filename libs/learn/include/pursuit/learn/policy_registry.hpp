#pragma once
// Policies by name: `--policy tpm` and an experiment's `behaviour: proportional` resolve here.

#include <memory>
#include <string>
#include <vector>

#include "pursuit/learn/head_controllers.hpp"
#include "pursuit/learn/policy.hpp"

namespace pursuit::learn {

struct PolicyOptions {
  HeadControllerConfig head;  // camera calibration and rate for the hand-coded head controllers
};

const std::vector<std::string>& BuiltInPolicies();
// Throws core::UsageError listing the known names for an unknown one.
std::unique_ptr<Policy> MakePolicy(const std::string& name, const PolicyOptions& options);

}  // namespace pursuit::learn
