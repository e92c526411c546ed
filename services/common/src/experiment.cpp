#include "pursuit/services/experiment.hpp"

#include <algorithm>
#include <filesystem>

#include "pursuit/core/errors.hpp"
#include "pursuit/learn/checkpoint_description.hpp"
#include "pursuit/learn/learners.hpp"
#include "pursuit/robots/policies.hpp"
#include "pursuit/robots/registry.hpp"

namespace pursuit::services {

namespace {

void CheckScenarioName(const core::ConfigNode& node, const std::string& key,
                       const std::string& name) {
  if (robots::Robots().FindForScenario(name) != nullptr) return;
  node.Problems().Add(node.Where(key) + ": unknown scenario '" + name +
                      "'; known scenarios: " + core::JoinNames(KnownScenarios()));
}

void CheckPolicyName(const core::ConfigNode& node, const std::string& key,
                     const std::string& name) {
  const auto known = robots::KnownPolicies(robots::Robots());
  if (std::find(known.begin(), known.end(), name) != known.end()) return;
  node.Problems().Add(node.Where(key) + ": unknown policy '" + name +
                      "'; known policies: " + core::JoinNames(known));
}

// Every evaluated policy must be able to act in every evaluated scenario: a baseline of that
// scenario's robot, or the trained learner on a scenario of the training one's sizes.
void CheckEvaluations(const Experiment& e, const robots::Scenario& trained) {
  std::vector<std::string> problems;
  for (const auto& name : e.eval.scenarios) {
    const auto scenario = robots::Robots().Build(name, ScenarioOverrides(e, name),
                                                 e.source_file + ": scenarios");
    for (const auto& policy : e.eval.policies) {
      if (learn::FindLearner(policy) != nullptr) {
        if (scenario->Observation().size != trained.Observation().size ||
            scenario->Action().Size() != trained.Action().Size()) {
          problems.push_back(e.source_file + ": eval.scenarios: " + name + " cannot evaluate " +
                             policy + " trained on " + trained.Name() + " (" +
                             std::to_string(trained.Observation().size) + " observed and " +
                             std::to_string(trained.Action().Size()) + " action values there, " +
                             std::to_string(scenario->Observation().size) + " and " +
                             std::to_string(scenario->Action().Size()) + " here)");
        }
        continue;
      }
      try {
        robots::MakePolicy(policy, *scenario, robots::Robots());
      } catch (const core::UsageError& err) {
        problems.push_back(e.source_file + ": eval.policies: " + err.what());
      }
    }
  }
  if (!problems.empty()) throw core::ConfigError(problems);
}

}  // namespace

bool IsLearningBehaviour(const std::string& behaviour) {
  return learn::FindLearner(behaviour) != nullptr;
}

bool IsOnPolicyBehaviour(const std::string& behaviour) {
  const auto* learner = learn::FindLearner(behaviour);
  return learner != nullptr && learner->on_policy;
}

bool IsReplayingBehaviour(const std::string& behaviour) {
  const auto* learner = learn::FindLearner(behaviour);
  return learner != nullptr && learner->replays;
}

std::vector<std::string> KnownScenarios() { return robots::Robots().Scenarios(); }

std::string ReplayingLearners() {
  std::vector<std::string> names;
  for (const auto& l : learn::Learners()) {
    if (l.replays) names.push_back(l.name);
  }
  return core::JoinNames(names);
}

std::string ScenarioOverrides(const Experiment& experiment, const std::string& scenario) {
  auto it = experiment.scenario_yaml.find(scenario);
  return it == experiment.scenario_yaml.end() ? std::string() : it->second;
}

Experiment LoadExperiment(const std::string& file, const std::vector<std::string>& overrides) {
  return ExperimentFrom(core::ConfigNode::LoadFile(file), file, overrides);
}

Experiment LoadExperimentText(const std::string& yaml, const std::string& origin,
                              const std::vector<std::string>& overrides) {
  return ExperimentFrom(core::ConfigNode::LoadString(yaml, origin), origin, overrides);
}

std::string EvaluationOverrides(const std::string& policy, const std::string& scenario,
                                const std::string& experiment_file,
                                const std::vector<std::string>& sets) {
  if (!experiment_file.empty()) {
    return ScenarioOverrides(LoadExperiment(experiment_file, sets), scenario);
  }
  if (!std::filesystem::is_regular_file(policy)) {
    if (!sets.empty()) {
      throw core::UsageError("--set overrides a key of an experiment: give --experiment, or a "
                             "checkpoint that records the experiment it was trained with");
    }
    return "";
  }
  const auto description = learn::ReadCheckpointDescription(policy);
  if (!description || description->experiment_yaml.empty()) {
    if (!sets.empty()) {
      throw core::UsageError("--set: checkpoint " + policy + " does not record the experiment it "
                             "was trained with; give --experiment");
    }
    return "";
  }
  return ScenarioOverrides(
      LoadExperimentText(description->experiment_yaml,
                         "checkpoint " + policy + ": its experiment", sets),
      scenario);
}

namespace {

void ReadTrain(const core::ConfigNode& train, Experiment& e) {
  train.RejectUnknownKeys(
      {"scenario", "behaviour", "episodes", "episodes_per_batch", "checkpoint_every",
       "sync_replay"});
  e.train.scenario = train.GetString("scenario", "");
  if (e.train.scenario.empty()) {
    train.Problems().Add(train.Where("scenario") + ": required; known scenarios: " +
                         core::JoinNames(KnownScenarios()));
  } else {
    CheckScenarioName(train, "scenario", e.train.scenario);
  }
  e.train.behaviour = train.GetString("behaviour", e.train.behaviour);
  CheckPolicyName(train, "behaviour", e.train.behaviour);
  e.train.episodes = train.GetInt("episodes", e.train.episodes, 0, 10000000);
  e.train.episodes_per_batch =
      train.GetInt("episodes_per_batch", e.train.episodes_per_batch, 1, 100000);
  e.train.checkpoint_every =
      train.GetInt("checkpoint_every", e.train.checkpoint_every, 0, 10000000);
  e.train.sync_replay = train.GetBool("sync_replay", e.train.sync_replay);
  if (e.train.sync_replay && !IsReplayingBehaviour(e.train.behaviour)) {
    train.Problems().Add(train.Where("sync_replay") +
                         ": replaying between batches needs a replaying learner; train.behaviour "
                         "is " + e.train.behaviour + " (accepted with sync_replay: " +
                         ReplayingLearners() + ")");
  }
}

void ReadEval(const core::ConfigNode& eval, Experiment& e) {
  eval.RejectUnknownKeys({"scenarios", "policies", "episodes", "repeats", "every",
                          "curve_scenario", "keep_best"});
  // Default: every scenario of the training scenario's robot.
  if (const auto* robot = robots::Robots().FindForScenario(e.train.scenario)) {
    e.eval.scenarios = robot->Scenarios();
  }
  e.eval.scenarios = eval.GetStringList("scenarios", e.eval.scenarios);
  for (const auto& s : e.eval.scenarios) CheckScenarioName(eval, "scenarios", s);
  e.eval.policies = eval.GetStringList("policies", {e.train.behaviour});
  for (const auto& p : e.eval.policies) CheckPolicyName(eval, "policies", p);
  e.eval.episodes = eval.GetInt("episodes", e.eval.episodes, 1, 1000000);
  e.eval.repeats = eval.GetInt("repeats", e.eval.repeats, 1, 1000);
  e.eval.every = eval.GetInt("every", e.eval.every, 0, 1000000);
  e.eval.curve_scenario = eval.GetString("curve_scenario", e.train.scenario);
  CheckScenarioName(eval, "curve_scenario", e.eval.curve_scenario);
  if (e.eval.every > 0 && !IsReplayingBehaviour(e.train.behaviour)) {
    eval.Problems().Add(eval.Where("every") + ": evaluating during training needs checkpoints " +
                        "mid-run, which " + ReplayingLearners() + " runs write; this run trains " +
                        e.train.behaviour + " (use 0)");
  }
  e.eval.keep_best = eval.GetBool("keep_best", e.eval.keep_best);
  if (e.eval.keep_best && e.eval.every == 0) {
    eval.Problems().Add(eval.Where("keep_best") +
                        ": choosing the best checkpoint needs evaluations during training; set "
                        "eval.every to N > 0 episodes");
  }
}

void ReadServices(const core::ConfigNode& services, Experiment& e) {
  services.RejectUnknownKeys({"simulators", "slots", "lanes", "stepping_threads",
                              "extracting_threads", "lease_s", "wait_for_services_s"});
  e.services.simulators = services.GetInt("simulators", e.services.simulators, 1, 64);
  e.services.slots = services.GetInt("slots", e.services.slots, 1, 256);
  e.services.lanes = services.GetInt("lanes", e.services.lanes, 1, 256);
  e.services.stepping_threads =
      services.GetInt("stepping_threads", e.services.stepping_threads, 1, 256);
  e.services.extracting_threads =
      services.GetInt("extracting_threads", e.services.extracting_threads, 1, 256);
  e.services.lease_s = services.GetDouble("lease_s", e.services.lease_s, 0.5, 3600.0);
  e.services.wait_for_services_s =
      services.GetDouble("wait_for_services_s", e.services.wait_for_services_s, 1.0, 3600.0);
}

// The learner section's replay keys here; each learner's own keys by its library.
void ReadLearner(const core::ConfigNode& root, Experiment& e) {
  const auto learner = root.Child("learner");
  std::vector<std::string> learner_keys{"replay_ratio", "min_replay"};
  for (const auto& k : learn::LearnerSectionKeys()) learner_keys.push_back(k);
  learner.RejectUnknownKeys(learner_keys);
  e.learner.replay_ratio = learner.GetDouble("replay_ratio", e.learner.replay_ratio, 0.0, 1000.0);
  e.learner.min_replay = learner.GetInt("min_replay", e.learner.min_replay, 1, 100000000);
  learn::ApplyLearnerSections(root, e.learner, e.seed);
}

void ReadScenarios(const core::ConfigNode& scenarios, Experiment& e) {
  for (const auto& name : scenarios.Keys()) {
    CheckScenarioName(scenarios, name, name);
    const auto node = scenarios.Child(name);
    // Validates the overrides with file and line.
    if (const auto* robot = robots::Robots().FindForScenario(name)) {
      robot->CheckOverrides(name, node);
    }
    e.scenario_yaml[name] = node.Dump();
  }
}

// The learners act at the training scenario's rate, with its observation and action spec; a
// hand-coded behaviour must be able to act in it.
void CheckTrainedBehaviour(Experiment& e, const robots::Scenario& trained,
                           const std::string& file) {
  const std::string why_not =
      learn::FitLearners(e.learner, robots::LearnerSpecOf(trained), e.train.behaviour);
  if (!why_not.empty()) {
    throw core::ConfigError({file + ": train.behaviour: " + e.train.behaviour +
                             " cannot act in scenario " + e.train.scenario + ": " + why_not});
  }
  if (!IsLearningBehaviour(e.train.behaviour)) {
    try {
      robots::MakePolicy(e.train.behaviour, trained, robots::Robots());
    } catch (const core::UsageError& err) {
      throw core::ConfigError({file + ": train.behaviour: " + err.what()});
    }
  }
}

}  // namespace

Experiment ExperimentFrom(core::ConfigNode root, const std::string& file,
                          const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) root.ApplyOverride(o);
  std::vector<std::string> top_keys{"name", "seed", "train", "eval", "services", "learner",
                                    "scenarios"};
  for (const auto& k : learn::LearnerTopLevelKeys()) top_keys.push_back(k);
  root.RejectUnknownKeys(top_keys);

  Experiment e;
  e.source_file = file;
  e.name = root.GetString("name", "");
  if (e.name.empty()) root.Problems().Add(file + ": name: required (the experiment's name)");
  e.seed = static_cast<uint64_t>(root.GetInt("seed", 1, 0, 2147483647));
  ReadTrain(root.Child("train"), e);
  ReadEval(root.Child("eval"), e);
  ReadServices(root.Child("services"), e);
  ReadLearner(root, e);
  ReadScenarios(root.Child("scenarios"), e);
  root.Problems().ThrowIfAny();

  const auto trained = robots::Robots().Build(
      e.train.scenario, ScenarioOverrides(e, e.train.scenario), file + ": scenarios");
  CheckTrainedBehaviour(e, *trained, file);
  CheckEvaluations(e, *trained);
  e.effective_yaml = root.Dump() + "\n";
  return e;
}

}  // namespace pursuit::services
