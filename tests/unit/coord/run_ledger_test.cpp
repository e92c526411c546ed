// The coordinator's ledger to JSON and back: the fields a resume reads survive the round trip,
// and a ledger of another format, or missing a field, is refused naming it.
#include "pursuit/coord/run_ledger.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace pursuit::coord {
namespace {

RunLedger Example() {
  RunLedger l;
  l.experiment = "head-swing-wfnn";
  l.seed = 7;
  l.behaviour = "wfnn";
  l.episodes_planned = 80;
  l.episodes_done = 3;
  l.returns = {{0, -12.5}, {2, -3.25}};
  l.lengths = {{0, 90}, {2, 88}};
  l.failed = {1};
  l.env_steps = 178;
  l.transitions_published = 178;
  l.metrics_rows = 1;
  l.batch_reward = -3.25;
  l.batch_episodes = 1;
  l.train_s = 4.5;
  l.resumed = nlohmann::json::array({{{"from_checkpoint_seq", 1}}});
  return l;
}

TEST(RunLedger, RoundTripsThroughJson) {
  const nlohmann::json j = Example().ToJson(1.7e9);
  EXPECT_EQ(j["format"], 1);
  EXPECT_EQ(j["episodes"], nlohmann::json::parse("[[0, -12.5, 90], [2, -3.25, 88]]"));
  EXPECT_EQ(j["next_episode_id"], 3);  // past the failed episode 1 and the committed 2
  EXPECT_EQ(j["episodes_committed"], 2);
  const RunLedger back = RunLedger::FromJson(nlohmann::json::parse(j.dump()));
  EXPECT_EQ(back.returns, Example().returns);
  EXPECT_EQ(back.lengths, Example().lengths);
  EXPECT_EQ(back.failed, Example().failed);
  EXPECT_EQ(back.seed, 7U);
  EXPECT_EQ(back.episodes_done, 3U);
  EXPECT_EQ(back.metrics_rows, 1);
  EXPECT_DOUBLE_EQ(back.train_s, 4.5);
  EXPECT_EQ(back.resumed, Example().resumed);
  EXPECT_EQ(back.ToJson(1.7e9), j);
}

TEST(RunLedger, AnotherFormatOrAMissingFieldIsRefused) {
  nlohmann::json j = Example().ToJson(0);
  j["format"] = 2;
  EXPECT_THROW(RunLedger::FromJson(j), std::invalid_argument);
  j = Example().ToJson(0);
  j.erase("env_steps");
  try {
    RunLedger::FromJson(j);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("env_steps: missing"), std::string::npos) << e.what();
  }
  j = Example().ToJson(0);
  j["episodes"] = nlohmann::json::parse("[[0, \"x\", 90]]");
  EXPECT_THROW(RunLedger::FromJson(j), std::invalid_argument);
  EXPECT_THROW(RunLedger::FromJson(nlohmann::json::array()), std::invalid_argument);
}

}  // namespace
}  // namespace pursuit::coord
