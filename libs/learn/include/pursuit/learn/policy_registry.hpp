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

// `spec` is a built-in name or the path of a checkpoint (a learner saved by a run, e.g.
// runs/<run>/checkpoints/latest). A checkpoint is loaded frozen: exploration off, no learning.
// Throws core::UsageError naming the file and the problem: missing file, not a checkpoint, a
// checkpoint of another algorithm, or of another observation/action size than
// `observation_size`/`action_size`.
std::unique_ptr<Policy> LoadPolicy(const std::string& spec, const PolicyOptions& options,
                                   int observation_size, int action_size);

}  // namespace pursuit::learn
