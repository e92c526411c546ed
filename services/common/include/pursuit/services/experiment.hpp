#pragma once
// An experiment file (deploy/experiments/*.yaml) mapped onto the libraries' config structs. This
// is the one place where YAML becomes configuration; every problem in a file is reported at once
// (file, line, key, accepted values) by a ConfigError.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "pursuit/core/config_node.hpp"
#include "pursuit/learn/learner_configs.hpp"

namespace pursuit::services {

struct TrainSection {
  std::string scenario;            // required: a scenario of a registered robot
  std::string behaviour = "tpm";  // policy acting in training episodes
  int episodes = 16;
  int episodes_per_batch = 4;     // one metrics.csv row per batch
  // A learning behaviour's checkpoint (with the coordinator's ledger) every this many committed
  // episodes (on-policy learners: updates, at the batch boundary), and one at the end (also on
  // SIGINT/SIGTERM); 0: only the one at the end.
  int checkpoint_every = 20;
  // true (wfnn runs): the episodes of a batch all act with the same weights, and the learner
  // replays between batches: the run holds a batch's experience until the batch is done,
  // publishes it in episode order and waits for the learner to pay its replay debt before the
  // next batch starts (as tests/bench/wfnn_head_study.cpp does in-process). false: the learner
  // replays beside acting, so the acting weights can lag the experience.
  bool sync_replay = false;
};

struct EvalSection {
  std::vector<std::string> scenarios;  // default: every scenario of the training robot
  std::vector<std::string> policies{};  // empty: the training behaviour
  int episodes = 10;
  int repeats = 1;
  // > 0: after every this many training episodes the run pauses, checkpoints, and the evaluator
  // runs the checkpoint on the training scenario (report.json's eval_curve; wfnn runs only).
  int every = 0;
  // The scenario those evaluations run (eval.curve_scenario; empty: the training scenario). A
  // mobile/forage run is evaluated on mobile/servo, where servoing is measured.
  std::string curve_scenario;
  // true: those evaluations run held-out episodes (seeds of their own, not the final
  // evaluation's), and the final evaluation runs the checkpoint that scored the highest success
  // rate there (a tie: the later one), kept as <run>/best.learner; report.json's best_checkpoint
  // says which (docs/running.md).
  bool keep_best = false;
};

struct ServicesSection {
  int simulators = 2;       // simulator processes started by `pursuit train` (embedded mode)
  int slots = 2;            // parallel environments per simulator
  // Each simulator's --lanes: its slots stepped and published in that many independent groups
  // (1: one batch of all slots per step; more hide a round trip, at a batch per lane per step).
  int lanes = 1;
  // Each simulator's --stepping-threads and perception's --extracting-threads: 1 does every
  // env's step (and frame) of a batch on the thread that received it; more use idle cores
  // (docs/results/pipeline.md has when that pays).
  int stepping_threads = 1;
  int extracting_threads = 1;
  double lease_s = 15.0;    // an episode with no sample for this long is re-run elsewhere
  double wait_for_services_s = 30.0;
};

// How a learner service trains its learning behaviours (WFNN, PPO) on pooled experience: each
// learner's configuration (learn::LearnerConfigs, fitted to the training scenario), and the
// replay schedule of the replaying ones.
struct LearnerSection : learn::LearnerConfigs {};

struct Experiment {
  std::string name;
  uint64_t seed = 1;
  TrainSection train;
  EvalSection eval;
  ServicesSection services;
  LearnerSection learner;
  // Scenario overrides as YAML text, by scenario name; sent with every EpisodeCommand.
  std::map<std::string, std::string> scenario_yaml;
  std::string source_file;
  std::string effective_yaml;  // the file with --set overrides applied, as run
};

// Loads, applies `overrides` ("a.b=value"), validates; throws core::UsageError/ConfigError.
Experiment LoadExperiment(const std::string& file, const std::vector<std::string>& overrides);
// The same from YAML text (e.g. the experiment a checkpoint records); `origin` names it in errors.
Experiment LoadExperimentText(const std::string& yaml, const std::string& origin,
                              const std::vector<std::string>& overrides);
Experiment ExperimentFrom(core::ConfigNode root, const std::string& file,
                          const std::vector<std::string>& overrides);

// The scenario overrides `pursuit eval`/`probe` run `policy` on `scenario` with: those of
// `experiment_file` (with `sets`) when one is given; else, for a checkpoint that records the
// experiment it was trained with, that experiment's (with `sets`); else none. Throws
// core::UsageError for `sets` with nothing to apply them to.
std::string EvaluationOverrides(const std::string& policy, const std::string& scenario,
                                const std::string& experiment_file,
                                const std::vector<std::string>& sets);

// Every known scenario name, of every registered robot.
std::vector<std::string> KnownScenarios();

// Learning behaviours that learn on-policy (PPO): their experience is streamed step by step and
// their batches are exactly the steps acted by one policy version.
bool IsOnPolicyBehaviour(const std::string& behaviour);

// Names of the learning algorithms a learner trains (as opposed to fixed controllers).
bool IsLearningBehaviour(const std::string& behaviour);

// Learners that replay off-policy and checkpoint mid-run (sync_replay, eval.every, --resume,
// continuing after a lost learner), and their names joined for messages.
bool IsReplayingBehaviour(const std::string& behaviour);
std::string ReplayingLearners();

// Scenario overrides of `experiment` for `scenario` ("" when none).
std::string ScenarioOverrides(const Experiment& experiment, const std::string& scenario);

}  // namespace pursuit::services
