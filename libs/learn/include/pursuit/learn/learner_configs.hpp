#pragma once
// The configuration of every learner an experiment may train, read from the experiment's YAML
// (`learner.wfnn`, and the top-level `ppo` section of seed 002's Table 5.1) and fitted to the
// training scenario's spec. The one place where learner YAML becomes configuration.

#include <string>
#include <vector>

#include "pursuit/core/config_node.hpp"
#include "pursuit/learn/learners.hpp"
#include "pursuit/learn/ppo_config.hpp"
#include "pursuit/learn/reward_view.hpp"
#include "pursuit/learn/wfnn_config.hpp"
#include "pursuit/learn/wfnn_team.hpp"

namespace pursuit::learn {

struct LearnerConfigs {
  WfnnConfig wfnn;  // control period and action bounds follow the training scenario
  // Observation and action sizes and bounds follow the training scenario's spec;
  // total_timesteps is ppo_iterations * timesteps_per_batch (the linear schedule's horizon).
  PpoConfig ppo;
  int ppo_iterations = 550;  // seed 002 §5.3; `--set ppo.iterations=N` shortens a run
  // How a hosted WFNN learner trains beside acting.
  double replay_ratio = 10;  // replay updates owed per transition received (seed 001: "replayed
                             // repeatedly"); the learner trains until it has paid them
  int min_replay = 200;      // no training before the buffer holds this many transitions
  // learner.wfnn.reward's view of the training scenario (FitLearners), empty: the env's reward.
  RewardView wfnn_reward_view;
  // learner.team: WFNN behaviours learning side by side (seed 001 §6); each member starts from
  // learner.wfnn. Empty unless the experiment names members.
  WfnnTeamConfig wfnn_team;
};

// Keys the learners own at the top level of an experiment, and under its `learner` mapping.
const std::vector<std::string>& LearnerTopLevelKeys();
const std::vector<std::string>& LearnerSectionKeys();

// Reads the learners' sections of an experiment's root node, each learner seeded with `seed`
// unless its section sets its own; problems are recorded in the node's problem list.
void ApplyLearnerSections(const core::ConfigNode& root, LearnerConfigs& configs, uint64_t seed);

// Fits every learner that can act in `spec` to its sizes, bounds and rate (a learner that cannot
// keeps its defaults: a learner service hosts every learner, trained or not). Returns why
// `behaviour`, when it is a learner, cannot act in `spec` with its configuration ("" otherwise).
std::string FitLearners(LearnerConfigs& configs, const LearnerSpec& spec,
                        const std::string& behaviour);

}  // namespace pursuit::learn
