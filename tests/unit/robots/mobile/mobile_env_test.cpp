// The mobile env end to end in-process: what a reset shows (carpet ahead; in mobile/servo a
// target the grid detects), the veto's executed action, determinism per seed, the hard-wired
// servo reaching the goal, and the clear errors of bad scenarios.
#include "pursuit/robots/mobile/mobile_env.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../sim_test_util.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/robots/mobile/mobile_controllers.hpp"
#include "pursuit/robots/mobile/mobile_features.hpp"
#include "pursuit/robots/mobile/mobile_observation.hpp"
#include "pursuit/robots/mobile/mobile_scenario.hpp"

namespace pursuit::sim {
namespace {

using robots::mobile::BuildMobileScenario;
using testing::Truth;

std::string Errors(const std::string& scenario, const std::string& yaml) {
  try {
    MobileEnv env(BuildMobileScenario(scenario, yaml, "test.yaml"));
  } catch (const core::ConfigError& e) {
    return e.what();
  } catch (const core::UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(MobileEnv, AServoEpisodeStartsWithTheTargetInViewAndTracked) {
  MobileEnv env(BuildMobileScenario("mobile/servo", "", "test"));
  perception::MobileFeatureExtractor features({});
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    env.Reset(seed);
    features.Reset();
    EXPECT_EQ(Truth(env, "in_view"), 1.0) << "seed " << seed;
    const auto f = features.Process(env.Reading().image, env.Reading().proprioception);
    EXPECT_TRUE(f.tracking) << "seed " << seed;
    // The tracked position agrees with the true one within a few pixels.
    EXPECT_NEAR(f.values[learn::kMobileX], Truth(env, "target_x"), 4.0 / 56) << "seed " << seed;
    EXPECT_NEAR(f.values[learn::kMobileY], Truth(env, "target_y"), 4.0 / 40) << "seed " << seed;
  }
}

TEST(MobileEnv, AnEpisodeIsAFunctionOfItsSeed) {
  MobileEnv a(BuildMobileScenario("mobile/wander", "", "test"));
  MobileEnv b(BuildMobileScenario("mobile/wander", "", "test"));
  a.Reset(7);
  b.Reset(3);
  b.Reset(7);
  const double action[2] = {0.3, 0.2};
  for (int i = 0; i < 20; ++i) {
    const auto oa = a.Step(action);
    const auto ob = b.Step(action);
    ASSERT_EQ(oa.reward, ob.reward) << "step " << i;
  }
  EXPECT_EQ(Truth(a, "x_m"), Truth(b, "x_m"));
  EXPECT_EQ(cv::norm(a.Reading().image, b.Reading().image, cv::NORM_L1), 0.0);
}

// A simulator slot runs training and evaluation episodes one after the other: what ran before
// must not change an episode, or a run would depend on which slot took which episode.
TEST(MobileEnv, AnEpisodeDoesNotDependOnTheEpisodesBeforeItInTheSameEnv) {
  for (const std::string scenario : {"mobile/servo", "mobile/wander"}) {
    MobileEnv a(BuildMobileScenario(scenario, "", "test"));
    MobileEnv b(BuildMobileScenario(scenario, "", "test"));
    b.Reset(3);
    for (int i = 0; i < 150; ++i) {
      const double before[2] = {0.9 * std::sin(0.3 * i), 0.8 * std::cos(0.17 * i)};
      if (b.Step(before).terminated) b.Reset(4 + i);
    }
    a.Reset(7);
    b.Reset(7);
    for (int i = 0; i < 60; ++i) {
      const double action[2] = {0.5 * std::cos(0.2 * i), 0.4 * std::sin(0.25 * i)};
      const auto oa = a.Step(action);
      const auto ob = b.Step(action);
      ASSERT_EQ(oa.reward, ob.reward) << scenario << " step " << i;
      ASSERT_EQ(cv::norm(a.Reading().image, b.Reading().image, cv::NORM_L1), 0.0)
          << scenario << " step " << i;
      if (oa.terminated) break;
    }
  }
}

TEST(MobileEnv, AVetoedStepReportsTheActionItExecuted) {
  // Drive straight on until something is close enough for the veto.
  MobileEnv env(BuildMobileScenario("mobile/wander", "layout: {partitions: 0, pillars: 0, ir_invisible_pillars: 0}", "t"));
  env.Reset(2);
  const double ahead[2] = {1.0, 0.0};  // full speed
  bool vetoed = false;
  for (int i = 0; i < 600 && !vetoed; ++i) {
    const StepOutcome out = env.Step(ahead);
    if (Truth(env, "vetoed") == 1.0) {
      vetoed = true;
      ASSERT_EQ(out.executed_action.size(), 2U);
      EXPECT_DOUBLE_EQ(out.executed_action[0], 0.0);
      EXPECT_NE(out.executed_action[1], 0.0);
    } else {
      EXPECT_TRUE(out.executed_action.empty());
    }
  }
  EXPECT_TRUE(vetoed);
  EXPECT_EQ(env.Collisions(), 0);  // the walls are seen by the ring, so the veto keeps clear
}

TEST(MobileEnv, TheHardwiredServoReachesTheGoalWithAnAlignedCamera) {
  const MobileScenarioConfig config = BuildMobileScenario("mobile/servo", "", "test");
  MobileEnv env(config);
  perception::MobileFeatureExtractor features({});
  learn::MobileControllerConfig c;
  c.camera = config.camera;
  auto servo = learn::MakeHardwiredServo(c);
  int reached = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    env.Reset(seed);
    features.Reset();
    StepOutcome out;
    do {
      const auto f = features.Process(env.Reading().image, env.Reading().proprioception);
      learn::Matrix obs(1, learn::kMobileObservationSize);
      for (int i = 0; i < learn::kMobileObservationSize; ++i) obs(0, i) = f.values[i];
      const learn::Matrix a = servo->Act(obs);
      const double action[2] = {a(0, 0), a(0, 1)};  // fractions of the bounds
      out = env.Step(action);
    } while (!out.terminated && !out.truncated);
    reached += out.success ? 1 : 0;
  }
  EXPECT_GE(reached, 5);
}

TEST(MobileEnv, BadScenariosSayWhichKeyAndWhatIsAccepted) {
  EXPECT_NE(Errors("mobile/wander", "layout: {pilars: 3}").find("pilars"), std::string::npos);
  const std::string outside = Errors("mobile/servo", "target_px: [200, 10]");
  EXPECT_NE(outside.find("outside the 112 x 80 image"), std::string::npos) << outside;
  const std::string no_carpet =
      Errors("mobile/wander", "camera: {pitch_deg: 1, hfov_deg: 20}\nlayout: {width_m: 4, "
                              "depth_m: 4, partitions: 0, pillars: 0, ir_invisible_pillars: 0, "
                              "plant_pot: false}");
  EXPECT_NE(no_carpet.find("no start pose has carpet in view"), std::string::npos) << no_carpet;
  const std::string crowded = Errors("mobile/wander", "layout: {width_m: 3, depth_m: 3, pillars: 9}");
  EXPECT_NE(crowded.find("no room for layout.pillars"), std::string::npos) << crowded;
  EXPECT_NE(Errors("mobile/fly", "").find("known: mobile/wander"), std::string::npos);
}

}  // namespace
}  // namespace pursuit::sim
