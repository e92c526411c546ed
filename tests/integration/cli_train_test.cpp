// `pursuit train` and `pursuit eval` as a user runs them: the CLI starts the simulator,
// perception, learner and evaluator as separate processes on a private DDS domain, coordinates
// the run and writes the run directory. Every transition must be accounted for.
#include <gtest/gtest.h>

#include <filesystem>

#include "pursuit/learn/checkpoint_description.hpp"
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

// train.sync_replay: the learner trains only between batches, and the run waits for it. 12
// episodes of 90 steps in batches of 4, 100 updates per transition: barriers after 4 and 8
// episodes, each after the whole debt of the transitions before it (more than the learner pays
// while the coordinator merely asks), and the last checkpoint after all of it. With the noise
// keyed by episode and step as well, a second run with the seed is the same run: the same
// returns and, bit for bit, the same learner.
TEST(CliTrain, SyncReplayWaitsForTheReplayDebtBetweenBatchesAndRepeatsARunExactly) {
  // The second run also asks for a checkpoint every 6 episodes, in the middle of the second
  // batch of 4: it is written at that batch's end instead, so the run stays the same.
  std::vector<nlohmann::json> reports;
  std::vector<std::string> outs;
  for (const char* name : {"train-sync-replay", "train-sync-replay-again"}) {
    const std::string out = FreshDir(name);
    outs.push_back(out);
    const std::string every = reports.empty() ? "20" : "6";
    const auto r = RunCommand(Bin("pursuit") + " train " + SourceDir() +
                              "/deploy/experiments/head-swing-wfnn.yaml --out " + out +
                              " --domain 199 --log-level warn --set train.episodes=12"
                              " --set train.sync_replay=true --set learner.replay_ratio=100"
                              " --set train.checkpoint_every=" + every +
                              " --set eval.every=0 --set 'eval.scenarios=[]'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    reports.push_back(ReadJson(out + "/report.json"));
  }
  const auto& report = reports[0];
  ASSERT_TRUE(report.contains("sync_replay")) << report.dump(2);
  EXPECT_EQ(report["sync_replay"]["barriers"], 2);
  EXPECT_EQ(report["sync_replay"]["updates_at_barriers"], nlohmann::json({36000, 72000}));
  EXPECT_EQ(report["checkpoint"]["replay_updates"], 100 * 12 * 90);
  EXPECT_EQ(report["env_steps"], 12 * 90);
  EXPECT_EQ(report["transitions"]["duplicates_at_learners"], 0);
  const auto& again = reports[1];
  EXPECT_EQ(again["sync_replay"]["barriers"], 1);  // the checkpoint after 8 episodes is the other
  EXPECT_EQ(again["checkpoints"]["written"][0]["episodes_done"], 8) << again.dump(2);
  EXPECT_EQ(again["checkpoints"]["written"][0]["replay_updates"], 72000) << again.dump(2);
  EXPECT_EQ(reports[1]["episode_returns"], report["episode_returns"]);
  // The same learner, bit for bit; the checkpoints' descriptions differ only in the experiment
  // they record (its checkpoint_every).
  std::vector<std::string> learners;
  for (const auto& out : outs) {
    const std::string bytes = ReadText(out + "/checkpoints/latest");
    learners.emplace_back(learn::SplitCheckpoint(bytes).learner_bytes);
  }
  EXPECT_EQ(learners[0], learners[1]);
}

// A checkpoint records what it is and where it was trained: evaluated without --experiment it
// runs with the scenario settings of its training (here head/swing with a one-step actuation
// delay and a 1.6 m pendulum), and gives the metrics it gives with that experiment.
TEST(CliEval, ACheckpointIsEvaluatedWithTheScenarioSettingsItWasTrainedWith) {
  const std::string experiment = SourceDir() + "/deploy/experiments/head-swing-wfnn.yaml";
  const std::string out = FreshDir("described-checkpoint");
  const auto trained = RunCommand(Bin("pursuit") + " train " + experiment + " --out " + out +
                                  " --domain 211 --log-level warn --set train.episodes=4"
                                  " --set eval.every=0 --set 'eval.scenarios=[]'");
  ASSERT_EQ(trained.exit_code, 0) << trained.output;
  const std::string checkpoint = out + "/checkpoints/latest";
  const auto description = learn::ReadCheckpointDescription(checkpoint);
  ASSERT_TRUE(description.has_value());
  EXPECT_EQ(description->algorithm, "wfnn");
  EXPECT_EQ(description->experiment, "head-swing-wfnn");
  EXPECT_EQ(description->trained_scenario, "head/swing");
  EXPECT_EQ(description->observation_size, 5);
  EXPECT_NE(description->experiment_yaml.find("action_delay_steps: 1"), std::string::npos);

  std::vector<nlohmann::json> answers;
  for (const std::string& extra : {std::string(), " --experiment " + experiment,
                                  std::string(" --set scenarios.head/swing.action_delay_steps=0")}) {
    const auto r = RunCommand(Bin("pursuit") + " eval --policy " + checkpoint +
                              " --scenario head/swing --episodes 2 --json --log-level warn"
                              " --domain 211 --out " + out + "/answer-" +
                              std::to_string(answers.size()) + ".json" + extra);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto json = nlohmann::json::parse(r.output.substr(r.output.find('{')));
    json.erase("policy");
    answers.push_back(std::move(json));
  }
  EXPECT_EQ(answers[0], answers[1]);
  EXPECT_NE(answers[0], answers[2]);  // --set still overrides what the checkpoint recorded
}

TEST(CliTrain, EvalEveryEvaluatesTheCheckpointDuringTrainingAndRecordsTheCurve) {
  const std::string out = FreshDir("train-eval-every");
  const auto r = RunCommand(Bin("pursuit") + " train " + SourceDir() +
                            "/deploy/experiments/head-swing-wfnn.yaml --out " + out +
                            " --domain 195 --set train.episodes=8 --set eval.every=4"
                            " --set learner.replay_ratio=10"
                            " --set eval.episodes=2 --set 'eval.policies=[wfnn]'"
                            " --set 'eval.scenarios=[head/swing]'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto report = ReadJson(out + "/report.json");
  const auto& c = report["eval_curve"];
  EXPECT_EQ(c["every_episodes"], 4);
  EXPECT_EQ(c["scenario"], "head/swing");
  EXPECT_NEAR(c["control_period_s"].get<double>(), 1.0 / 15.0, 1e-12);
  // After 4 episodes (a pause and a checkpoint mid-run) and after the last one; 90 steps each.
  ASSERT_EQ(c["points"].size(), 2U) << c.dump(2);
  double previous_s = 0.0;
  for (int i = 0; i < 2; ++i) {
    const auto& p = c["points"][i];
    EXPECT_EQ(p["episodes"], 4 * (i + 1));
    EXPECT_EQ(p["env_steps"], 360 * (i + 1));
    ASSERT_TRUE(p.contains("result")) << p.dump(2);
    EXPECT_EQ(p["result"]["scenario"], "head/swing");
    EXPECT_EQ(p["result"]["episodes"], 2);
    EXPECT_TRUE(p["result"]["lag_s"].is_number());
    // Training time leaves the evaluation pauses out, and grows from point to point.
    EXPECT_GT(p["train_s"].get<double>(), previous_s);
    EXPECT_LE(p["train_s"].get<double>(), report["train_s"].get<double>() + 1e-9);
    previous_s = p["train_s"].get<double>();
  }
  const auto& first = c["first_lag_within_one_period"];
  if (!first.is_null()) {
    EXPECT_TRUE(first["env_steps"] == 360 || first["env_steps"] == 720) << first.dump();
  }
  EXPECT_EQ(report["checkpoints"]["written"][0]["episodes_done"], 4);
  EXPECT_TRUE(std::filesystem::exists(out + "/eval_curve.png"));
  EXPECT_NE(ReadText(out + "/report.md").find("Evaluation during training"), std::string::npos);
  // The curve's last point and the final evaluation run the same checkpoint on the same seeds.
  EXPECT_EQ(c["points"][1]["result"]["lag_s"], report["eval"]["head/swing"]["lag_s"]);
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
