// The robot registry: robots found by scenario and name, refused duplicates, and a toy robot
// registered from the test tree running episodes in-process through the same interfaces the
// services use (Env factory, feature extractor, baseline, evaluation).
#include <gtest/gtest.h>

#include "pursuit/core/errors.hpp"
#include "pursuit/robots/policies.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/robots/head/head_robot.hpp"
#include "toy_robot.hpp"

namespace pursuit::robots {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(RobotRegistry, FindsRobotsByScenarioAndName) {
  RobotRegistry registry;
  registry.Add(std::make_unique<testing::ToyRobot>());
  EXPECT_EQ(registry.ForScenario("toy/reach").Name(), "toy");
  EXPECT_EQ(registry.Find("toy"), registry.FindForScenario("toy/reach"));
  EXPECT_EQ(registry.Find("head"), nullptr);
  EXPECT_EQ(registry.Scenarios(), std::vector<std::string>{"toy/reach"});
  const std::string error = ErrorOf([&] { registry.ForScenario("toy/fly"); });
  EXPECT_EQ(error, "unknown scenario 'toy/fly'; known scenarios: toy/reach");
}

TEST(RobotRegistry, RefusesATakenNameOrScenario) {
  RobotRegistry registry;
  registry.Add(std::make_unique<testing::ToyRobot>());
  EXPECT_THROW(registry.Add(std::make_unique<testing::ToyRobot>()), std::invalid_argument);
  EXPECT_THROW(registry.Add(nullptr), std::invalid_argument);
}

TEST(RobotRegistry, BuiltInRobotsOwnTheirScenarios) {
  const auto& r = Robots();
  EXPECT_EQ(r.ForScenario("head/swing").Name(), "head");
  EXPECT_EQ(r.ForScenario("snake/eval").Name(), "snake");
  EXPECT_EQ(r.ForScenario("mobile/servo").Name(), "mobile");
  EXPECT_EQ(r.FindForProbe("joint-position"), r.Find("head"));
  EXPECT_EQ(KnownPolicies(r),
            (std::vector<std::string>{"gait-steer", "hardwired", "hardwired-servo",
                                      "hardwired-wander", "ppo", "proportional", "tpm", "wfnn",
                                      "wfnn-team"}));
}

TEST(ToyRobot, RunsEpisodesInProcessAndItsBaselineReachesTheTarget) {
  RobotRegistry registry;
  registry.Add(std::make_unique<testing::ToyRobot>());
  const auto scenario = registry.Build("toy/reach", "", "test");
  const auto env = scenario->MakeEnv();
  const auto extractor = registry.Find("toy")->MakeFeatureExtractor({});
  const auto policy = MakePolicy("toy-pd", *scenario, registry);
  const auto evaluation = scenario->MakeEvaluation(1);
  int successes = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    env->Reset(seed);
    extractor->Reset();
    coord::CompletedEpisode episode;
    for (;;) {
      Features f;
      std::string error;
      ASSERT_TRUE(extractor->Process(env->Reading().image, env->Reading().proprioception, f,
                                     error))
          << error;
      learn::Matrix obs(1, 2);
      obs << f.values[0], f.values[1];
      const learn::Matrix a = policy->Act(obs);
      const std::vector<double> action{a(0, 0)};
      const sim::StepOutcome out = env->Step(action);
      if (out.truncated || out.terminated) {
        episode.success = out.success;
        break;
      }
    }
    successes += episode.success ? 1 : 0;
    evaluation->AddEpisode(0, episode);
  }
  EXPECT_GE(successes, 7);
  EXPECT_DOUBLE_EQ(evaluation->Summary()["success_mean"].get<double>(), successes / 8.0);
}

TEST(ToyRobot, LearnersActWithItsSpecAndOtherRobotsBaselinesAreRefused) {
  RobotRegistry registry;
  registry.Add(std::make_unique<testing::ToyRobot>());
  registry.Add(head::MakeHeadRobot());
  const auto scenario = registry.Build("toy/reach", "", "test");
  const auto ppo = MakePolicy("ppo", *scenario, registry);
  EXPECT_EQ(ppo->ObservationSize(), 2);
  EXPECT_EQ(ppo->ActionSize(), 1);
  const std::string tpm = ErrorOf([&] { MakePolicy("tpm", *scenario, registry); });
  EXPECT_NE(tpm.find("tpm is a baseline of the head and cannot act in scenario toy/reach"),
            std::string::npos)
      << tpm;
  const std::string wfnn = ErrorOf([&] { MakePolicy("wfnn", *scenario, registry); });
  EXPECT_NE(wfnn.find("policy wfnn cannot act in scenario toy/reach"), std::string::npos) << wfnn;
}

}  // namespace
}  // namespace pursuit::robots
