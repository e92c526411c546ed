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
#include "pursuit/learn/wfnn_config.hpp"
#include "pursuit/sim/head_config.hpp"

namespace pursuit::services {

struct TrainSection {
  std::string scenario = "head/swing";
  std::string behaviour = "tpm";  // policy acting in training episodes
  int episodes = 16;
  int episodes_per_batch = 4;     // one metrics.csv row per batch
};

struct EvalSection {
  std::vector<std::string> scenarios{"head/swing", "head/static"};
  std::vector<std::string> policies{};  // empty: the training behaviour
  int episodes = 10;
  int repeats = 1;
};

struct ServicesSection {
  int simulators = 2;       // simulator processes started by `pursuit train` (embedded mode)
  int slots = 2;            // parallel environments per simulator
  double lease_s = 15.0;    // an episode with no sample for this long is re-run elsewhere
  double wait_for_services_s = 30.0;
};

// How a learner service trains its learning behaviours (WFNN) on pooled experience.
struct LearnerSection {
  learn::WfnnConfig wfnn;    // control period and action bounds follow the training scenario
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

// Names of the learning algorithms a learner trains (as opposed to fixed controllers).
bool IsLearningBehaviour(const std::string& behaviour);

// Scenario overrides of `experiment` for `scenario` ("" when none).
std::string ScenarioOverrides(const Experiment& experiment, const std::string& scenario);

}  // namespace pursuit::services
