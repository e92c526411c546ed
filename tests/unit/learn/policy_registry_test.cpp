// Policy registry: the built-in names, MakePolicy for the snake controller and PPO, and
// LoadPolicy telling PPO checkpoints, WFNN checkpoints and other files apart.

#include "pursuit/learn/policy_registry.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pursuit/core/errors.hpp"
#include "pursuit/learn/ppo_learner.hpp"
#include "pursuit/learn/snake_controllers.hpp"
#include "pursuit/learn/wfnn.hpp"

namespace pursuit::learn {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test under the system temp directory.
class PolicyRegistryFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("pursuit-policy-registry-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& bytes) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  fs::path dir_;
};

std::string PpoBytes(const PpoConfig& config) {
  PpoLearner learner(config);
  std::stringstream ss;
  learner.Serialize(ss);
  return ss.str();
}

PpoConfig PpoShape(int observations, int actions) {
  PpoConfig c;
  c.observation_size = observations;
  c.action_size = actions;
  c.hidden_sizes = {8};
  c.action_low.assign(static_cast<size_t>(actions), -1.0);
  c.action_high.assign(static_cast<size_t>(actions), 1.0);
  c.timesteps_per_batch = 64;
  return c;
}

std::string LoadError(const std::string& spec, int observations, int actions) {
  try {
    LoadPolicy(spec, {}, observations, actions);
  } catch (const core::UsageError& e) {
    return e.what();
  }
  ADD_FAILURE() << "LoadPolicy(" << spec << ") did not throw";
  return "";
}

TEST(PolicyRegistry, BuiltInNamesAreSortedAndComplete) {
  const auto& names = BuiltInPolicies();
  EXPECT_EQ(names, (std::vector<std::string>{"gait-steer", "ppo", "proportional", "tpm", "wfnn"}));
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  for (const auto& name : names) {
    const auto policy = MakePolicy(name, {});
    ASSERT_NE(policy, nullptr) << name;
    EXPECT_EQ(policy->Name(), name);
  }
  try {
    MakePolicy("pid", {});
    FAIL();
  } catch (const core::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "unknown policy 'pid'; known policies: gait-steer, ppo, proportional, tpm, wfnn"),
              std::string::npos)
        << e.what();
  }
}

TEST(PolicyRegistry, GaitSteerUsesTheSnakeOptions) {
  PolicyOptions options;
  options.snake.steer_gain = 0.7;
  options.snake.max_bias = 6.0;
  const auto policy = MakePolicy("gait-steer", options);
  auto* gait = dynamic_cast<GaitSteerController*>(policy.get());
  ASSERT_NE(gait, nullptr);
  EXPECT_EQ(gait->Config().steer_gain, 0.7);
  EXPECT_EQ(gait->Config().max_bias, 6.0);
  EXPECT_EQ(policy->ObservationSize(), kSnakeObservationSize);
  EXPECT_EQ(policy->ActionSize(), 1);
  // Same object through LoadPolicy by name.
  EXPECT_EQ(LoadPolicy("gait-steer", options, kSnakeObservationSize, 1)->Name(), "gait-steer");
}

TEST(PolicyRegistry, PpoIsAnUntrainedLearnerOfTheOptionsShape) {
  PolicyOptions options;
  options.ppo = PpoShape(49, 1);
  options.ppo.action_low = {-10.0};
  options.ppo.action_high = {10.0};
  const auto policy = MakePolicy("ppo", options);
  auto* ppo = dynamic_cast<PpoLearner*>(policy.get());
  ASSERT_NE(ppo, nullptr);
  EXPECT_EQ(policy->ObservationSize(), 49);
  EXPECT_EQ(policy->ActionSize(), 1);
  EXPECT_EQ(ppo->Config().action_high[0], 10.0);
  EXPECT_EQ(ppo->Iterations(), 0);
  EXPECT_EQ(policy->Version(), 1U);
  // Defaults: the direct agent's 49 observations and 8 joint actions.
  EXPECT_EQ(MakePolicy("ppo", {})->ActionSize(), 8);
  // An invalid configuration says what is wrong.
  options.ppo.action_size = 0;
  EXPECT_THROW(MakePolicy("ppo", options), core::ConfigError);
}

TEST_F(PolicyRegistryFiles, PpoCheckpointLoadsFrozen) {
  const PpoConfig config = PpoShape(5, 1);
  const std::string path = Write("latest", PpoBytes(config));
  const auto policy = LoadPolicy(path, {}, 5, 1);
  auto* ppo = dynamic_cast<PpoLearner*>(policy.get());
  ASSERT_NE(ppo, nullptr);
  EXPECT_FALSE(ppo->Exploration());
  EXPECT_EQ(ppo->Config().hidden_sizes, std::vector<int>{8});
  const Matrix obs = Matrix::Random(3, 5);
  EXPECT_EQ(policy->Act(obs), policy->Act(obs));  // the mean, no sampling
}

TEST_F(PolicyRegistryFiles, PpoCheckpointOfAnotherShapeNamesFileAndSizes) {
  const std::string path = Write("latest", PpoBytes(PpoShape(3, 1)));
  const std::string error = LoadError(path, 5, 2);
  EXPECT_NE(error.find("checkpoint " + path +
                       ": a ppo checkpoint for 3 observations and 1 action, but this scenario "
                       "needs 5 observations and 2 actions"),
            std::string::npos)
      << error;
}

TEST_F(PolicyRegistryFiles, UnreadablePpoCheckpointSaysSo) {
  const std::string bytes = PpoBytes(PpoShape(3, 1));
  const std::string truncated = Write("truncated", bytes.substr(0, bytes.size() / 2));
  std::string error = LoadError(truncated, 3, 1);
  EXPECT_NE(error.find("checkpoint " + truncated + " is a ppo checkpoint that cannot be loaded"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("stream ended"), std::string::npos) << error;
  // The header alone (what the CLI test writes) is also recognised as ppo.
  error = LoadError(Write("header", std::string("PURSPPO\0xx", 10)), 5, 1);
  EXPECT_NE(error.find("a ppo checkpoint"), std::string::npos) << error;
}

TEST_F(PolicyRegistryFiles, WfnnCheckpointStillLoads) {
  WfnnConfig config;
  const WfnnLearner learner(config);
  const std::string path = Write("wfnn", learner.Serialize());
  const auto policy = LoadPolicy(path, {}, config.state_size, config.action_size);
  EXPECT_EQ(policy->Name(), "wfnn");
  const std::string error = LoadError(path, config.state_size + 1, config.action_size);
  EXPECT_NE(error.find("checkpoint " + path + ": wfnn policy expects observation size"),
            std::string::npos)
      << error;
}

TEST_F(PolicyRegistryFiles, OtherFilesAndMissingPathsAreRefused) {
  const std::string junk = Write("junk", "hello");
  std::string error = LoadError(junk, 5, 1);
  EXPECT_NE(error.find("checkpoint " + junk + ": not a Pursuit checkpoint"), std::string::npos)
      << error;
  error = LoadError(Write("empty", ""), 5, 1);
  EXPECT_NE(error.find("not a Pursuit checkpoint"), std::string::npos) << error;
  error = LoadError((dir_ / "missing").string(), 5, 1);
  EXPECT_NE(error.find("is neither a built-in controller (known: gait-steer, ppo, proportional, "
                       "tpm, wfnn) nor an existing checkpoint file"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace pursuit::learn
