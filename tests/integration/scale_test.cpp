// More envs than Fast DDS's default resource limits allow (10 instances per topic): 16 envs on 4
// simulator processes run a training run with no stalled episode and none run again (issue:
// many envs, fast and steady). Domain 216.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace pursuit::testing {
namespace {

TEST(Scale, SixteenEnvsOnFourSimulatorsRunWithoutAStall) {
  const std::string out = FreshDir("scale-16");
  const auto r = RunCommand(
      Bin("pursuit") + " train " + SourceDir() + "/deploy/experiments/head-tpm.yaml --out " + out +
      " --domain 216 --log-level warn --set services.simulators=4 --set services.slots=4"
      " --set train.episodes=32 --set train.episodes_per_batch=16 --set eval.scenarios=[]"
      " --set scenarios.head/swing.episode_s=10");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto report = ReadJson(out + "/report.json");
  const auto& t = report["transitions"];
  EXPECT_EQ(t["committed_episodes"], 32);
  EXPECT_EQ(t["failed_episodes"], 0);
  // A stalled env's episode would have been re-run elsewhere after its lease.
  EXPECT_EQ(t["retried_attempts"], 0) << t.dump();
  EXPECT_EQ(t["received_by_learners"], t["published"]);
}

}  // namespace
}  // namespace pursuit::testing
