#pragma once
// An experiment file (deploy/experiments/*.yaml) mapped onto the libraries' config structs. This
// is the one place where YAML becomes configuration; every problem in a file is reported at once
// (file, line, key, accepted values) by a ConfigError.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "pursuit/core/config_node.hpp"
#include "pursuit/learn/policy_registry.hpp"
#include "pursuit/learn/ppo_config.hpp"
#include "pursuit/learn/wfnn_config.hpp"
#include "pursuit/sim/head_config.hpp"

namespace pursuit::services {

struct TrainSection {
  std::string scenario = "head/swing";
  std::string behaviour = "tpm";  // policy acting in training episodes
  int episodes = 16;
  int episodes_per_batch = 4;     // one metrics.csv row per batch
  // A learning behaviour's checkpoint (with the coordinator's ledger) every this many committed
  // episodes, and one at the end (also on SIGINT/SIGTERM); 0: only the one at the end.
  int checkpoint_every = 20;
  // true (wfnn runs): the episodes of a batch all act with the same weights, and the learner
  // replays between batches: the run holds a batch's experience until the batch is done,
  // publishes it in episode order and waits for the learner to pay its replay debt before the
  // next batch starts (as tests/bench/wfnn_head_study.cpp does in-process). false: the learner
  // replays beside acting, so the acting weights can lag the experience.
  bool sync_replay = false;
};

struct EvalSection {
  std::vector<std::string> scenarios{"head/swing", "head/static"};
  std::vector<std::string> policies{};  // empty: the training behaviour
  int episodes = 10;
  int repeats = 1;
  // > 0: after every this many training episodes the run pauses, checkpoints, and the evaluator
  // runs the checkpoint on the training scenario (report.json's eval_curve; wfnn runs only).
  int every = 0;
};

struct ServicesSection {
  int simulators = 2;       // simulator processes started by `pursuit train` (embedded mode)
  int slots = 2;            // parallel environments per simulator
  double lease_s = 15.0;    // an episode with no sample for this long is re-run elsewhere
  double wait_for_services_s = 30.0;
};

// How a learner service trains its learning behaviours (WFNN, PPO) on pooled experience.
struct LearnerSection {
  learn::WfnnConfig wfnn;    // control period and action bounds follow the training scenario
  // The experiment's top-level `ppo` section (Table 5.1 of seed 002). Observation and action
  // sizes and bounds follow the training scenario's control mode; total_timesteps is
  // ppo_iterations * timesteps_per_batch (the linear schedule's horizon).
  learn::PpoConfig ppo;
  int ppo_iterations = 550;  // seed 002 §5.3; `--set ppo.iterations=N` shortens a run
  double replay_ratio = 10;  // replay updates owed per transition received (seed 001: "replayed
                             // repeatedly"); the learner trains until it has paid them
  int min_replay = 200;      // no training before the buffer holds this many transitions
};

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

// Scenario defaults for `name` with `overrides_yaml` applied. `origin` names the text in errors.
sim::HeadScenarioConfig BuildHeadScenario(const std::string& name,
                                          const std::string& overrides_yaml,
                                          const std::string& origin);

// Applies a scenario mapping onto `config`, recording problems in the node's problem list.
void ApplyHeadScenario(const core::ConfigNode& node, sim::HeadScenarioConfig& config);

// Calibration of the hand-coded head controllers for a scenario's camera, joint and rate.
learn::PolicyOptions HeadPolicyOptions(const sim::HeadScenarioConfig& scenario);

// What a policy needs to know of any scenario (head or snake): calibration of the hand-coded
// controllers, and the observation and action sizes and bounds of a learner.
struct ScenarioShape {
  learn::PolicyOptions options;
  int observation_size = 0;
  int action_size = 0;
  std::vector<double> action_low;
  std::vector<double> action_high;
};
// Throws core::UsageError/ConfigError as the scenario builders do.
ScenarioShape ShapeOfScenario(const std::string& scenario, const std::string& overrides_yaml,
                              const std::string& origin);

// Every known scenario name, head and snake.
std::vector<std::string> KnownScenarios();

// Learning behaviours that learn on-policy (PPO): their experience is streamed step by step and
// their batches are exactly the steps acted by one policy version.
bool IsOnPolicyBehaviour(const std::string& behaviour);

// Names of the learning algorithms a learner trains (as opposed to fixed controllers).
bool IsLearningBehaviour(const std::string& behaviour);

// Scenario overrides of `experiment` for `scenario` ("" when none).
std::string ScenarioOverrides(const Experiment& experiment, const std::string& scenario);

}  // namespace pursuit::services
