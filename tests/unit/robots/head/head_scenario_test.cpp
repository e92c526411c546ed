#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pursuit/core/errors.hpp"
#include "pursuit/robots/head/head_config.hpp"
#include "pursuit/robots/head/head_env.hpp"

namespace pursuit::sim {
namespace {

TEST(HeadScenario, KnownNames) {
  EXPECT_EQ(KnownHeadScenarios(), (std::vector<std::string>{"head/static", "head/swing"}));
  for (const std::string& name : KnownHeadScenarios()) {
    EXPECT_EQ(DefaultHeadScenario(name).name, name);
  }
  EXPECT_EQ(DefaultHeadScenario("head/swing").target, HeadTargetKind::kSwing);
  EXPECT_EQ(DefaultHeadScenario("head/static").target, HeadTargetKind::kStatic);
}

TEST(HeadScenario, UnknownNameListsKnownOnes) {
  try {
    (void)DefaultHeadScenario("head/nope");
    FAIL() << "expected UsageError";
  } catch (const core::UsageError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'head/nope'"), std::string::npos) << what;
    EXPECT_NE(what.find("head/static, head/swing"), std::string::npos) << what;
  }
}

TEST(HeadScenario, InvalidConfigReportsEveryProblem) {
  HeadScenarioConfig config = DefaultHeadScenario("head/static");
  config.camera.width = 0;
  config.joint.lower_limit = 1.0;
  config.hand.bearings_deg.clear();
  try {
    HeadEnv env(config);
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.Problems().size(), 3U) << e.what();
    EXPECT_NE(std::string(e.what()).find("camera.width"), std::string::npos);
  }
}

}  // namespace
}  // namespace pursuit::sim
