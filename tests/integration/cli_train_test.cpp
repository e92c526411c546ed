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

namespace pursuit::testing {
namespace {

TEST(CliProbe, EvaluatorAnswersWithCurveAndModelFits) {
  const std::string dir = FreshDir("probe");
  const std::string out = dir + "/answer.json";
  const auto r = RunCommand(Bin("pursuit") +
                            " probe --policy tpm --probe target-position --json --log-level warn "
                            "--domain 145 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto json = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  for (const char* key : {"r_pendulum", "rmse_pendulum", "r_static", "rmse_static", "x",
                          "acceleration", "pendulum", "static"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  EXPECT_EQ(json["x"].size(), json["acceleration"].size());
  // The static-target model of this probe is TPM's own response.
  EXPECT_NEAR(json["r_static"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(json["rmse_static"].get<double>(), 0.0, 1e-9);
  EXPECT_LT(json["r_pendulum"].get<double>(), 0.0);  // TPM moves towards a target, not with it
  EXPECT_TRUE(std::filesystem::exists(dir + "/answer.png"));
}

TEST(CliProbe, UnknownProbeAndPolicyAreClearErrors) {
  auto r = RunCommand(Bin("pursuit") + " probe --policy tpm --probe swing --domain 145");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("known probes: joint-position, target-position"), std::string::npos)
      << r.output;
  r = RunCommand(Bin("pursuit") + " probe --policy /no/such/ckpt --probe joint-position");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("nor an existing checkpoint file"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace pursuit::testing
