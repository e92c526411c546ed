#include "pursuit/learn/policy_registry.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "pursuit/core/errors.hpp"
#include "pursuit/learn/ppo_learner.hpp"
#include "pursuit/learn/wfnn.hpp"

namespace pursuit::learn {

const std::vector<std::string>& BuiltInPolicies() {
  static const std::vector<std::string> kNames{"gait-steer", "ppo", "proportional", "tpm", "wfnn"};
  return kNames;
}

std::unique_ptr<Policy> MakePolicy(const std::string& name, const PolicyOptions& options) {
  if (name == "gait-steer") return std::make_unique<GaitSteerController>(options.snake);
  if (name == "ppo") return std::make_unique<PpoLearner>(options.ppo);
  if (name == "tpm") {
    TpmConfig config;
    config.head = options.head;
    return std::make_unique<TpmController>(config);
  }
  if (name == "proportional") {
    ProportionalConfig config;
    config.head = options.head;
    return std::make_unique<ProportionalController>(config);
  }
  if (name == "wfnn") {
    // An untrained learner with the head defaults, its rate and velocity ceiling from `options`.
    WfnnConfig config;
    config.control_period_s = options.head.control_period_s;
    config.action_low = {-options.head.max_velocity};
    config.action_high = {options.head.max_velocity};
    return std::make_unique<WfnnLearner>(config);
  }
  throw core::UsageError("unknown policy '" + name +
                         "'; known policies: " + core::JoinNames(BuiltInPolicies()));
}

namespace {

std::string Plural(int n, const char* noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::unique_ptr<Policy> LoadPpo(const std::string& spec, const std::string& data,
                                int observation_size, int action_size) {
  std::istringstream in(data);
  std::unique_ptr<PpoLearner> learner;
  try {
    learner = PpoLearner::Load(in);
  } catch (const core::UsageError& e) {
    throw core::UsageError("checkpoint " + spec +
                           " is a ppo checkpoint that cannot be loaded: " + e.what());
  }
  if (learner->ObservationSize() != observation_size || learner->ActionSize() != action_size) {
    throw core::UsageError("checkpoint " + spec + ": a ppo checkpoint for " +
                           Plural(learner->ObservationSize(), "observation") + " and " +
                           Plural(learner->ActionSize(), "action") + ", but this scenario needs " +
                           Plural(observation_size, "observation") + " and " +
                           Plural(action_size, "action"));
  }
  learner->SetExploration(false);
  return learner;
}

}  // namespace

std::unique_ptr<Policy> LoadPolicy(const std::string& spec, const PolicyOptions& options,
                                   int observation_size, int action_size) {
  for (const auto& name : BuiltInPolicies()) {
    if (name == spec) return MakePolicy(spec, options);
  }
  if (!std::filesystem::is_regular_file(spec)) {
    throw core::UsageError("policy '" + spec + "' is neither a built-in controller (known: " +
                           core::JoinNames(BuiltInPolicies()) +
                           ") nor an existing checkpoint file");
  }
  std::ifstream in(spec, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const std::string data = bytes.str();
  if (data.rfind("PURSPPO", 0) == 0) return LoadPpo(spec, data, observation_size, action_size);
  if (data.rfind(std::string(kWfnnMagic), 0) != 0) {
    throw core::UsageError("checkpoint " + spec +
                           ": not a Pursuit checkpoint (neither a wfnn nor a ppo learner's); "
                           "give a checkpoint file of a run or a built-in controller");
  }
  try {
    auto learner = WfnnLearner::Deserialize(data);
    learner->CheckCompatible(observation_size, action_size);
    learner->SetExploration(false);
    return learner;
  } catch (const std::invalid_argument& e) {
    throw core::UsageError("checkpoint " + spec + ": " + e.what());
  }
}

}  // namespace pursuit::learn
