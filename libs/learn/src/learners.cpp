#include "pursuit/learn/learners.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "pursuit/core/errors.hpp"
#include "pursuit/learn/checkpoint_codec.hpp"
#include "pursuit/learn/checkpoint_description.hpp"
#include "hosted_learners.hpp"
#include "pursuit/learn/learner_configs.hpp"
#include "pursuit/learn/ppo_learner.hpp"
#include "pursuit/learn/wfnn.hpp"
#include "pursuit/learn/wfnn_team.hpp"

namespace pursuit::learn {

namespace {

std::string Plural(int n, const char* noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string NotALearner(const std::string& name) {
  return "'" + name + "' is not a learner; known learners: " + core::JoinNames(LearnerNames());
}

}  // namespace

namespace {

std::unique_ptr<Policy> LoadPpo(const std::string& bytes) {
  std::istringstream in(bytes);
  auto learner = PpoLearner::Load(in);
  learner->SetExploration(false);
  return learner;
}

std::unique_ptr<Policy> LoadWfnn(const std::string& bytes) {
  auto learner = WfnnLearner::Deserialize(bytes);
  learner->SetExploration(false);
  return learner;
}

std::unique_ptr<Policy> LoadWfnnTeam(const std::string& bytes) {
  auto team = std::make_unique<WfnnTeamPolicy>(DeserializeWfnnTeam(bytes));
  team->SetExploration(false);
  return team;
}

std::vector<LearnerTraits>& MutableLearners() {
  static std::vector<LearnerTraits> learners{
      {"ppo", /*on_policy=*/true, /*replays=*/false,
       [](const LearnerConfigs& c) { return MakePpoHostedLearner(c); },
       [](const LearnerConfigs& c) { return std::make_unique<PpoLearner>(c.ppo); },
       std::string(kPpoMagic), LoadPpo},
      {"wfnn", /*on_policy=*/false, /*replays=*/true,
       [](const LearnerConfigs& c) { return MakeWfnnHostedLearner(c); },
       [](const LearnerConfigs& c) { return std::make_unique<WfnnLearner>(c.wfnn); },
       std::string(kWfnnMagic), LoadWfnn},
      {std::string(kWfnnTeamAlgorithm), /*on_policy=*/false, /*replays=*/true,
       [](const LearnerConfigs& c) { return MakeWfnnTeamHostedLearner(c); },
       [](const LearnerConfigs& c) { return std::make_unique<WfnnTeamPolicy>(c.wfnn_team); },
       std::string(kWfnnTeamMagic), LoadWfnnTeam},
  };
  return learners;
}
}  // namespace

const std::vector<LearnerTraits>& Learners() { return MutableLearners(); }

void RegisterLearner(LearnerTraits traits) {
  auto& learners = MutableLearners();
  for (auto& l : learners) {
    if (l.name == traits.name) {
      l = std::move(traits);
      return;
    }
  }
  learners.push_back(std::move(traits));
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
  const LearnerTraits& learner = *FindLearner(name);
  if (!learner.make) {
    throw core::UsageError("learner '" + name + "' cannot be evaluated untrained; give one of its "
                           "checkpoint files");
  }
  return learner.make(configs);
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
  } catch (const CheckpointFormatError& e) {
    throw CheckpointFormatError("checkpoint " + path + ": " + e.what());
  }
  // The longest magic the bytes begin with ("pursuit-wfnn-team" begins with "pursuit-wfnn").
  const LearnerTraits* learner = nullptr;
  for (const auto& l : Learners()) {
    if (!l.magic.empty() && l.load && data.rfind(l.magic, 0) == 0 &&
        (learner == nullptr || l.magic.size() > learner->magic.size())) {
      learner = &l;
    }
  }
  if (learner == nullptr) {
    throw CheckpointFormatError("checkpoint " + path +
                                ": not a Pursuit checkpoint (of none of the learners " +
                                core::JoinNames(LearnerNames()) +
                                "); give a checkpoint file of a run or a built-in controller");
  }
  std::unique_ptr<Policy> policy;
  try {
    policy = learner->load(data);
  } catch (const CheckpointFormatError& e) {
    throw CheckpointFormatError("checkpoint " + path + " is a " + learner->name +
                                " checkpoint that cannot be loaded: " + e.what());
  }
  if (policy->ObservationSize() != observation_size || policy->ActionSize() != action_size) {
    throw CheckpointFormatError("checkpoint " + path + ": a " + learner->name +
                                " checkpoint for " + Plural(policy->ObservationSize(), "observation") +
                                " and " + Plural(policy->ActionSize(), "action") +
                                ", but this scenario needs " + Plural(observation_size, "observation") +
                                " and " + Plural(action_size, "action"));
  }
  return policy;
}

}  // namespace pursuit::learn
