// `pursuit train` and `pursuit eval` as a user runs them: the CLI starts the simulator,
// perception, learner and evaluator as separate processes on a private DDS domain, coordinates
// the run and writes the run directory. Every transition must be accounted for.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.hpp"

namespace pursuit::testing {
namespace {

const std::string kExperiment = SourceDir() + "/deploy/experiments/head-tpm.yaml";

TEST(CliTrain, FiveServicesCompleteAnExperimentWithEveryTransitionAccountedFor) {
  const std::string out = FreshDir("train");
  const auto r = RunCommand(Bin("pursuit") + " train " + kExperiment + " --out " + out +
                            " --domain 141 --set train.episodes=6 --set eval.episodes=2 "
                            "--set services.simulators=2 --set services.slots=2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("run directory: " + out), std::string::npos) << r.output;
  const auto report = ReadJson(out + "/report.json");
  EXPECT_EQ(report["experiment"], "head-tpm");
  EXPECT_EQ(report["episodes"], 6);
  // head/swing episodes in this experiment last 12 s at 15 Hz: 180 actions each.
  EXPECT_EQ(report["env_steps"], 6 * 180);
  const auto& t = report["transitions"];
  EXPECT_EQ(t["published"], 6 * 180);
  EXPECT_EQ(t["received_by_learners"], 6 * 180);
  EXPECT_EQ(t["duplicates_at_learners"], 0);
  EXPECT_EQ(t["duplicates_dropped"], 0);
  EXPECT_EQ(t["failed_episodes"], 0);
  for (const char* scenario : {"head/swing", "head/static"}) {
    const auto& e = report["eval"][scenario];
    for (const char* key : {"success_mean", "success_std", "episodes", "repeats",
                            "position_bias_px", "position_std_px", "velocity_bias_pxps",
                            "velocity_std_pxps", "lag_s", "settle_s", "overshoot_px"}) {
      EXPECT_TRUE(e.contains(key)) << scenario << " lacks " << key;
    }
    EXPECT_EQ(e["episodes"], 2);
  }
  // TPM keeps both targets tracked in these short evaluations.
  EXPECT_EQ(report["eval"]["head/swing"]["success_mean"], 1.0);
  EXPECT_TRUE(report["eval"]["head/static"]["settle_s"].is_number());
  for (const char* f : {"config.yaml", "metrics.csv", "report.md", "training_reward.png",
                        "tpm_head-swing_angles.png", "logs/simulator-0.log"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  }
}

TEST(CliEval, JsonAnswerHasTheHeadMetrics) {
  const std::string out = FreshDir("eval") + "/answer.json";
  const auto r = RunCommand(Bin("pursuit") +
                            " eval --policy proportional --scenario head/static --episodes 2 "
                            "--json --log-level warn --domain 142 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto json = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_EQ(json["episodes"], 2);
  EXPECT_EQ(json["repeats"], 1);
  EXPECT_EQ(json["policy"], "proportional");
  EXPECT_TRUE(json["settle_s"].is_number());
  EXPECT_TRUE(std::filesystem::exists(out));  // the answer is stored, with the trace
  EXPECT_TRUE(ReadJson(out).contains("trace"));
}

}  // namespace
}  // namespace pursuit::testing
