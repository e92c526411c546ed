#include "pursuit/learn/learners.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "pursuit/core/errors.hpp"
#include "pursuit/learn/checkpoint_description.hpp"
#include "pursuit/learn/learner_configs.hpp"
#include "pursuit/learn/ppo_learner.hpp"
#include "pursuit/learn/wfnn.hpp"

namespace pursuit::learn {

namespace {

std::string Plural(int n, const char* noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string NotALearner(const std::string& name) {
  return "'" + name + "' is not a learner; known learners: " + core::JoinNames(LearnerNames());
}

std::unique_ptr<Policy> LoadPpoCheckpoint(const std::string& path, const std::string& data,
                                          int observation_size, int action_size) {
  std::istringstream in(data);
  std::unique_ptr<PpoLearner> learner;
  try {
    learner = PpoLearner::Load(in);
  } catch (const core::UsageError& e) {
    throw core::UsageError("checkpoint " + path +
                           " is a ppo checkpoint that cannot be loaded: " + e.what());
  }
  if (learner->ObservationSize() != observation_size || learner->ActionSize() != action_size) {
    throw core::UsageError("checkpoint " + path + ": a ppo checkpoint for " +
                           Plural(learner->ObservationSize(), "observation") + " and " +
                           Plural(learner->ActionSize(), "action") + ", but this scenario needs " +
                           Plural(observation_size, "observation") + " and " +
                           Plural(action_size, "action"));
  }
  learner->SetExploration(false);
  return learner;
}

}  // namespace

const std::vector<LearnerTraits>& Learners() {
  static const std::vector<LearnerTraits> kLearners{
      {"ppo", /*on_policy=*/true, /*replays=*/false},
      {"wfnn", /*on_policy=*/false, /*replays=*/true},
  };
  return kLearners;
}

const LearnerTraits* FindLearner(const std::string& name) {
  for (const auto& l : Learners()) {
    if (l.name == name) return &l;
  }
  return nullptr;
}

std::vector<std::string> LearnerNames() {
  std::vector<std::string> names;
  for (const auto& l : Learners()) names.push_back(l.name);
  return names;
}

std::string LearnerCannotAct(const std::string& name, const LearnerSpec& spec) {
  if (FindLearner(name) == nullptr) return NotALearner(name);
  LearnerConfigs defaults;
  return FitLearners(defaults, spec, name);
}

std::unique_ptr<Policy> MakeLearner(const std::string& name, const LearnerSpec& spec) {
  if (FindLearner(name) == nullptr) throw core::UsageError(NotALearner(name));
  LearnerConfigs configs;  // the defaults, fitted to the spec
  const std::string why = FitLearners(configs, spec, name);
  if (!why.empty()) throw core::UsageError(why);
  if (name == "wfnn") return std::make_unique<WfnnLearner>(configs.wfnn);
  return std::make_unique<PpoLearner>(configs.ppo);
}

std::unique_ptr<Policy> LoadLearnerCheckpoint(const std::string& path, int observation_size,
                                              int action_size) {
  if (!std::filesystem::is_regular_file(path)) {
    throw core::UsageError("checkpoint " + path + ": no such file");
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const std::string whole = bytes.str();
  std::string data;
  try {
    data = std::string(SplitCheckpoint(whole).learner_bytes);
  } catch (const std::invalid_argument& e) {
    throw core::UsageError("checkpoint " + path + ": " + e.what());
  }
  if (data.rfind("PURSPPO", 0) == 0) {
    return LoadPpoCheckpoint(path, data, observation_size, action_size);
  }
  if (data.rfind(std::string(kWfnnMagic), 0) != 0) {
    throw core::UsageError("checkpoint " + path +
                           ": not a Pursuit checkpoint (neither a wfnn nor a ppo learner's); "
                           "give a checkpoint file of a run or a built-in controller");
  }
  try {
    auto learner = WfnnLearner::Deserialize(data);
    learner->CheckCompatible(observation_size, action_size);
    learner->SetExploration(false);
    return learner;
  } catch (const std::invalid_argument& e) {
    throw core::UsageError("checkpoint " + path + ": " + e.what());
  }
}

}  // namespace pursuit::learn
