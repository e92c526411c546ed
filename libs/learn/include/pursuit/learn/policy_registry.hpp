#pragma once
// Policies by name: `--policy tpm` and an experiment's `behaviour: proportional` resolve here,
// and checkpoints of the learners (wfnn, ppo) by path.

#include <memory>
#include <string>
#include <vector>

#include "pursuit/learn/head_controllers.hpp"
#include "pursuit/learn/policy.hpp"
#include "pursuit/learn/ppo_config.hpp"
#include "pursuit/learn/snake_controllers.hpp"

namespace pursuit::learn {

struct PolicyOptions {
  HeadControllerConfig head;    // camera calibration and rate for the hand-coded head controllers
  SnakeControllerConfig snake;  // camera and gait-bias range for the snake's gait-steer
  PpoConfig ppo;                // sizes, bounds and hyperparameters of an untrained "ppo"
};

// {"gait-steer", "ppo", "proportional", "tpm", "wfnn"}, sorted.
const std::vector<std::string>& BuiltInPolicies();
// "gait-steer": GaitSteerController(options.snake); "ppo": an untrained PpoLearner(options.ppo);
// "wfnn": an untrained WfnnLearner for the head; "tpm", "proportional": the head controllers.
// Throws core::UsageError listing the known names for an unknown one (and core::ConfigError for
// an invalid options.ppo or options.snake when that policy is asked for).
std::unique_ptr<Policy> MakePolicy(const std::string& name, const PolicyOptions& options);

// `spec` is a built-in name or the path of a checkpoint (a learner saved by a run, e.g.
// runs/<run>/checkpoints/latest). A checkpoint is loaded frozen: exploration off, no learning.
// WFNN checkpoints (magic "pursuit-wfnn") and PPO checkpoints (magic "PURSPPO", format 2, which
// store their configuration) are recognised by their first bytes. Throws core::UsageError naming
// the file and the problem: missing file, "not a Pursuit checkpoint", an unreadable checkpoint,
// or one of another observation/action size than `observation_size`/`action_size` (what it has
// and what the scenario needs).
std::unique_ptr<Policy> LoadPolicy(const std::string& spec, const PolicyOptions& options,
                                   int observation_size, int action_size);

}  // namespace pursuit::learn
