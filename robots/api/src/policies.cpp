#include "pursuit/robots/policies.hpp"

#include <algorithm>
#include <filesystem>

#include "pursuit/core/errors.hpp"

namespace pursuit::robots {

std::vector<std::string> KnownPolicies(const RobotRegistry& registry) {
  std::vector<std::string> names = registry.Baselines();
  for (auto& l : learn::LearnerNames()) names.push_back(std::move(l));
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

learn::LearnerSpec LearnerSpecOf(const Scenario& scenario) {
  const ActionSpec action = scenario.Action();
  const ObservationSpec observation = scenario.Observation();
  return {observation.size, action.low, action.high, scenario.ControlPeriodS(),
          observation.names, scenario.RewardViews()};
}

std::unique_ptr<learn::Policy> MakePolicy(const std::string& spec, const Scenario& scenario,
                                          const RobotRegistry& registry) {
  const Robot& robot = registry.ForScenario(scenario.Name());
  const auto own = robot.Baselines();
  if (std::find(own.begin(), own.end(), spec) != own.end()) return scenario.MakeBaseline(spec);
  if (learn::FindLearner(spec) != nullptr) {
    try {
      return learn::MakeLearner(spec, LearnerSpecOf(scenario));
    } catch (const core::UsageError& e) {
      throw core::UsageError("policy " + spec + " cannot act in scenario " + scenario.Name() +
                             ": " + e.what());
    }
  }
  for (const auto& other : registry.All()) {
    const auto theirs = other->Baselines();
    if (std::find(theirs.begin(), theirs.end(), spec) != theirs.end()) {
      throw core::UsageError("policy " + spec + " is a baseline of the " + other->Name() +
                             " and cannot act in scenario " + scenario.Name() + " (the " +
                             robot.Name() + "'s baselines: " + core::JoinNames(own) + ")");
    }
  }
  if (!std::filesystem::is_regular_file(spec)) {
    throw core::UsageError("policy '" + spec + "' is neither a built-in controller (known: " +
                           core::JoinNames(KnownPolicies(registry)) +
                           ") nor an existing checkpoint file");
  }
  try {
    return learn::LoadLearnerCheckpoint(spec, scenario.Observation().size,
                                        scenario.Action().Size());
  } catch (const core::UsageError& e) {
    throw core::UsageError(std::string(e.what()) + " (scenario " + scenario.Name() + ")");
  }
}

}  // namespace pursuit::robots
