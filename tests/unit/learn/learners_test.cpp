// Learners by name: their kinds, untrained ones sized by a scenario's spec, and checkpoints
// told apart (PPO, WFNN, described or not, other files).

#include "pursuit/learn/learners.hpp"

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
#include "pursuit/learn/checkpoint_description.hpp"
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
    LoadLearnerCheckpoint(spec, observations, actions);
  } catch (const core::UsageError& e) {
    return e.what();
  }
  ADD_FAILURE() << "LoadLearnerCheckpoint(" << spec << ") did not throw";
  return "";
}

TEST(Learners, AreRegisteredByNameWithWhatKindOfLearnerEachIs) {
  EXPECT_EQ(LearnerNames(), (std::vector<std::string>{"ppo", "wfnn", "wfnn-team"}));
  EXPECT_TRUE(FindLearner("wfnn-team")->replays);
  EXPECT_FALSE(FindLearner("wfnn-team")->on_policy);
  ASSERT_NE(FindLearner("ppo"), nullptr);
  EXPECT_TRUE(FindLearner("ppo")->on_policy);
  EXPECT_FALSE(FindLearner("ppo")->replays);
  EXPECT_TRUE(FindLearner("wfnn")->replays);
  EXPECT_EQ(FindLearner("tpm"), nullptr);  // a robot's baseline, not a learner
}

TEST(Learners, AnUntrainedLearnerTakesTheScenariosSpec) {
  const LearnerSpec head{5, {-1.5}, {1.5}, 1.0 / 15.0, {}, {}};
  const auto wfnn = MakeLearner("wfnn", head);
  EXPECT_EQ(wfnn->ObservationSize(), 5);
  EXPECT_EQ(wfnn->ActionSize(), 1);
  EXPECT_EQ(dynamic_cast<WfnnLearner*>(wfnn.get())->Config().action_high[0], 1.5);
  const LearnerSpec snake{49, std::vector<double>(8, -1.0), std::vector<double>(8, 1.0), 0.05,
                          {}, {}};
  const auto ppo = MakeLearner("ppo", snake);
  EXPECT_EQ(ppo->ObservationSize(), 49);
  EXPECT_EQ(ppo->ActionSize(), 8);
}

TEST(Learners, OneThatCannotActInTheSpecSaysWhy) {
  const LearnerSpec snake{49, {-1.0}, {1.0}, 0.05, {}, {}};
  EXPECT_NE(LearnerCannotAct("wfnn", snake).find("the scenario observes 49 values"),
            std::string::npos)
      << LearnerCannotAct("wfnn", snake);
  EXPECT_THROW(MakeLearner("wfnn", snake), core::UsageError);
  EXPECT_NE(LearnerCannotAct("ppo", LearnerSpec{5, {}, {}, 0.1, {}, {}}).find("bounded action"),
            std::string::npos);
  EXPECT_NE(LearnerCannotAct("pid", snake).find("known learners: ppo, wfnn"), std::string::npos);
}

TEST_F(PolicyRegistryFiles, ADescribedCheckpointLoadsLikeItsLearner) {
  CheckpointDescription d;
  d.algorithm = "ppo";
  d.observation_size = 5;
  const std::string path = Write("described", DescribeCheckpoint(d, PpoBytes(PpoShape(5, 1))));
  EXPECT_EQ(LoadLearnerCheckpoint(path, 5, 1)->ObservationSize(), 5);
  const std::string cut = Write("cut", DescribeCheckpoint(d, "").substr(0, 30));
  EXPECT_NE(LoadError(cut, 5, 1).find("checkpoint description"), std::string::npos);
}

TEST_F(PolicyRegistryFiles, PpoCheckpointLoadsFrozen) {
  const PpoConfig config = PpoShape(5, 1);
  const std::string path = Write("latest", PpoBytes(config));
  const auto policy = LoadLearnerCheckpoint(path, 5, 1);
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
  const auto policy = LoadLearnerCheckpoint(path, config.state_size, config.action_size);
  EXPECT_EQ(policy->Name(), "wfnn");
  const std::string error = LoadError(path, config.state_size + 1, config.action_size);
  EXPECT_NE(error.find("checkpoint " + path + ": a wfnn checkpoint for 5 observations and 1 "
                       "action, but this scenario needs 6 observations and 1 action"),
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
  EXPECT_NE(error.find("missing: no such file"), std::string::npos) << error;
}

}  // namespace
}  // namespace pursuit::learn
