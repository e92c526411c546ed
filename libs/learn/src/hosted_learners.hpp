#pragma once
// Private to libs/learn: the hosted forms of the built-in learners (registered in learners.cpp).

#include <memory>

#include "pursuit/learn/hosted_learner.hpp"
#include "pursuit/learn/learner_configs.hpp"

namespace pursuit::learn {

// WFNN (seed 001): every received transition of the right sizes goes into its replay buffer and
// adds replay_ratio updates to a debt that its thread pays (training "when convenient", Fig. 4).
std::unique_ptr<HostedLearner> MakeWfnnHostedLearner(const LearnerConfigs& configs);

// A team of WFNN behaviours (wfnn_team.hpp, learner.team): one replay buffer and debt per member,
// every member fed every transition through its own reward view unless sharing is off.
std::unique_ptr<HostedLearner> MakeWfnnTeamHostedLearner(const LearnerConfigs& configs);

// PPO (seed 002), on-policy through a PpoOnPolicyHost; a snapshot after every update serves the
// checkpoints taken at batch boundaries.
std::unique_ptr<HostedLearner> MakePpoHostedLearner(const LearnerConfigs& configs);

}  // namespace pursuit::learn
