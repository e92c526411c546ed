// Bad input through the CLI: each gets a clear message (file, line, key, accepted values) and a
// non-zero exit, before any service starts.
#include <gtest/gtest.h>

#include "pursuit/services/child_process.hpp"
#include "test_support.hpp"

namespace pursuit::testing {
namespace {

CommandResult Train(const std::string& yaml_path, const std::string& extra = "") {
  return RunCommand(Bin("pursuit") + " train " + yaml_path + " --out " + FreshDir("bad-run") +
                    " --domain 143 " + extra);
}

TEST(CliBadInput, MissingExperimentFileNamesIt) {
  const auto r = Train("/nonexistent/exp.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/nonexistent/exp.yaml: cannot open"), std::string::npos) << r.output;
}

TEST(CliBadInput, MalformedYamlNamesFileAndLine) {
  const auto path = WriteFile(FreshDir("yaml") + "/bad.yaml", "name: x\ntrain: {episodes: [1\n");
  const auto r = Train(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(path + ":"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("malformed YAML"), std::string::npos) << r.output;
}

TEST(CliBadInput, EveryBadKeyIsReportedAtOnce) {
  const auto path = WriteFile(FreshDir("keys") + "/bad.yaml",
                              "name: x\n"
                              "train:\n"
                              "  scenario: head/nope\n"
                              "  behaviour: pid\n"
                              "  episodes: -3\n"
                              "services: {slots: many, stepping_threads: 0}\n");
  const auto r = Train(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(path + ":3: train.scenario: unknown scenario 'head/nope'; known "
                                 "scenarios: head/static, head/swing, snake/train, snake/eval"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(path + ":4: train.behaviour: unknown policy 'pid'; known policies: "
                                 "gait-steer, hardwired, hardwired-servo, hardwired-wander, "
                                 "ppo, proportional, tpm, wfnn"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(path + ":5: train.episodes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(path + ":6: services.slots: expected an integer"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(path + ":6: services.stepping_threads: 0 is out of range; accepted: "
                                 "[1, 256]"),
            std::string::npos)
      << r.output;
}

TEST(CliBadInput, EveryBadSnakeScenarioKeyIsReportedAtOnce) {
  const auto path = WriteFile(FreshDir("snake-keys") + "/bad.yaml",
                              "name: x\n"
                              "train: {scenario: snake/train, behaviour: ppo}\n"
                              "scenarios:\n"
                              "  snake/train:\n"
                              "    mode: sideways\n"
                              "    track:\n"
                              "      segments:\n"
                              "        - {kind: spiral}\n"
                              "        - {length_m: 3}\n"
                              "        - {kind: random-periods, period_min_steps: 50,"
                              " period_max_steps: 10}\n");
  const auto r = Train(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(path + ":5: scenarios.snake/train.mode: unknown value 'sideways'"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("accepted: direct, indirect, indirect-plus"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(path + ":8: scenarios.snake/train.track.segments[0].kind"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("segments[1].kind: required"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(path + ":10: scenarios.snake/train.track.segments[2].period_min_steps: "
                                 "must not exceed period_max_steps"),
            std::string::npos)
      << r.output;
}

TEST(CliBadInput, BehaviourOfTheOtherRobotIsRefused) {
  const auto path = WriteFile(FreshDir("snake-wfnn") + "/bad.yaml",
                              "name: x\ntrain: {scenario: snake/train, behaviour: wfnn}\n");
  auto r = Train(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("train.behaviour: wfnn cannot act in scenario snake/train: "
                          "learner.wfnn.state_scale and state_offset have 5 and 5 values, but "
                          "the scenario observes 49"),
            std::string::npos)
      << r.output;
  r = Train(SourceDir() + "/deploy/experiments/head-tpm.yaml",
            "--set train.behaviour=gait-steer");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("train.behaviour: policy gait-steer is a baseline of the snake and "
                          "cannot act in scenario head/swing"),
            std::string::npos)
      << r.output;
}

TEST(CliBadInput, BaselineThatCannotActInTheScenarioIsRefusedBeforeAnyEpisode) {
  // The snake's gait-steer steers the gait's bias: a direct-mode scenario has no bias to steer.
  const std::string direct = SourceDir() + "/deploy/experiments/snake-direct.yaml";
  auto r = RunCommand(Bin("pursuit") + " eval --policy gait-steer --scenario snake/train " +
                      "--experiment " + direct + " --episodes 1 --domain 143");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("policy gait-steer steers the gait's bias and cannot act in scenario "
                          "snake/train, whose mode is direct"),
            std::string::npos)
      << r.output;
  r = Train(direct, "--set 'eval.policies=[ppo, gait-steer]'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("eval.policies: policy gait-steer steers the gait's bias"),
            std::string::npos)
      << r.output;
  r = Train(direct, "--set train.behaviour=gait-steer");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("train.behaviour: policy gait-steer steers"), std::string::npos)
      << r.output;
  // A head baseline for a snake scenario, and a snake one for the head.
  r = RunCommand(Bin("pursuit") + " eval --policy tpm --scenario snake/eval --episodes 1 " +
                 "--domain 143");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("policy tpm is a baseline of the head and cannot act in scenario "
                          "snake/eval"),
            std::string::npos)
      << r.output;
  r = RunCommand(Bin("pursuit") + " probe --policy gait-steer --probe joint-position " +
                 "--domain 143");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("policy gait-steer is a baseline of the snake and cannot act in "
                          "scenario head/swing"),
            std::string::npos)
      << r.output;
}

TEST(CliBadInput, TrainScenarioIsRequired) {
  const auto path = WriteFile(FreshDir("no-scenario") + "/bad.yaml",
                              "name: x\ntrain: {behaviour: tpm}\n");
  const auto r = Train(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("train.scenario: required; known scenarios: head/static, head/swing, "
                          "snake/train, snake/eval"),
            std::string::npos)
      << r.output;
}

TEST(CliBadInput, EvalEveryNeedsAWfnnRun) {
  const auto r = Train(SourceDir() + "/deploy/experiments/head-tpm.yaml", "--set eval.every=4");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("eval.every: evaluating during training needs checkpoints"),
            std::string::npos)
      << r.output;
}

TEST(CliBadInput, KeepBestNeedsEvaluationsDuringTraining) {
  const auto r = Train(SourceDir() + "/deploy/experiments/head-swing-wfnn.yaml",
                       "--set eval.every=0 --set eval.keep_best=true");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("eval.keep_best: choosing the best checkpoint needs evaluations during "
                          "training; set eval.every"),
            std::string::npos)
      << r.output;
}

TEST(CliBadInput, SyncReplayNeedsAWfnnRun) {
  const auto r =
      Train(SourceDir() + "/deploy/experiments/head-tpm.yaml", "--set train.sync_replay=true");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("train.sync_replay: replaying between batches needs a replaying"),
            std::string::npos)
      << r.output;
}

TEST(CliBadInput, BadOverrideIsRejected) {
  const auto r = Train(SourceDir() + "/deploy/experiments/head-tpm.yaml",
                       "--set scenarios.head/swing.pendulum.length_m=-1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("scenarios.head/swing.pendulum.length_m"), std::string::npos)
      << r.output;
}

TEST(CliBadInput, EvalUnknownScenarioAndPolicyListTheKnownOnes) {
  auto r = RunCommand(Bin("pursuit") + " eval --policy tpm --scenario head/nope --domain 143");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("known scenarios: head/static, head/swing, snake/train, snake/eval"), std::string::npos)
      << r.output;
  r = RunCommand(Bin("pursuit") + " eval --policy pid --scenario head/swing --domain 143");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("(known: gait-steer, hardwired, hardwired-servo, hardwired-wander, ppo, "
                          "proportional, tpm, wfnn, wfnn-team)"),
            std::string::npos)
      << r.output;
}

TEST(CliBadInput, ExistingRunDirectoryIsNeverOverwritten) {
  const std::string out = FreshDir("existing");
  WriteFile(out + "/report.json", "{}");
  const auto r = RunCommand(Bin("pursuit") + " train " + SourceDir() +
                            "/deploy/experiments/head-tpm.yaml --out " + out + " --domain 143");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("not empty"), std::string::npos) << r.output;
  EXPECT_EQ(ReadJson(out + "/report.json"), nlohmann::json::object());
}

TEST(CliBadInput, EveryCommandHasHelp) {
  for (const std::string cmd : {"pursuit --help", "pursuit train --help", "pursuit eval --help",
                                "pursuit status --help", "pursuit-simulator --help",
                                "pursuit-perception --help", "pursuit-learner --help",
                                "pursuit-evaluator --help", "pursuit-coordinator --help"}) {
    const auto r = RunCommand(Bin("") + cmd);
    EXPECT_EQ(r.exit_code, 0) << cmd << "\n" << r.output;
    EXPECT_NE(r.output.find("--"), std::string::npos) << cmd;
  }
}

}  // namespace
}  // namespace pursuit::testing

#include "pursuit/learn/wfnn.hpp"

namespace pursuit::testing {
namespace {

CommandResult EvalPolicy(const std::string& policy) {
  return RunCommand(Bin("pursuit") + " eval --policy " + policy +
                    " --scenario head/static --episodes 1 --domain 144");
}

TEST(CliBadInput, MissingCheckpointIsNamed) {
  const auto r = EvalPolicy("/nonexistent/checkpoints/latest");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("'/nonexistent/checkpoints/latest' is neither a built-in controller "
                          "(known: gait-steer, hardwired, hardwired-servo, hardwired-wander, ppo, "
                          "proportional, tpm, wfnn, wfnn-team) nor an existing checkpoint file"),
            std::string::npos)
      << r.output;
}

TEST(CliBadInput, CheckpointOfAnotherAlgorithmIsRefused) {
  const auto path = WriteFile(FreshDir("ppo-ckpt") + "/latest", std::string("PURSPPO\0xx", 10));
  const auto r = EvalPolicy(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("a ppo checkpoint"), std::string::npos) << r.output;
  const auto junk = WriteFile(FreshDir("junk-ckpt") + "/latest", "hello");
  EXPECT_NE(EvalPolicy(junk).output.find("not a Pursuit checkpoint"), std::string::npos);
}

TEST(CliBadInput, CheckpointOfAnotherStateSizeIsRefused) {
  learn::WfnnConfig config;
  config.state_size = 3;
  config.state_offset = {0, 0, 0};
  config.state_scale = {1, 1, 1};
  const learn::WfnnLearner learner(config);
  const auto path = WriteFile(FreshDir("size-ckpt") + "/latest", learner.Serialize());
  const auto r = EvalPolicy(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("checkpoint " + path), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3"), std::string::npos) << r.output;
  // A head learner for the snake's 49 observations.
  const auto snake = RunCommand(Bin("pursuit") + " eval --policy " + path +
                                " --scenario snake/eval --episodes 1 --domain 144");
  EXPECT_EQ(snake.exit_code, 2);
  EXPECT_NE(snake.output.find("checkpoint " + path), std::string::npos) << snake.output;
}

TEST(CliBadInput, AnUnknownDdsProfileListsTheBuiltinOnes) {
  const auto r = RunCommand(Bin("pursuit") + " status --dds-profile udpp --wait 0.1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("'udpp' is neither a built-in profile (local, udp, discovery-client, "
                          "secure) nor a readable XML file"),
            std::string::npos)
      << r.output;
}

TEST(CliBadInput, AProfileMissingItsSettingsNamesThem) {
  // From the environment, as a service started by systemd gets it.
  auto r = RunCommand("env -u PURSUIT_DISCOVERY_SERVER PURSUIT_DDS_PROFILE=discovery-client " +
                      Bin("pursuit-simulator") + " --domain 144");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("needs the environment variable PURSUIT_DISCOVERY_SERVER_ADDRESS (set "
                          "PURSUIT_DISCOVERY_SERVER=host[:port]"),
            std::string::npos)
      << r.output;
  r = RunCommand("env PURSUIT_DDS_PROFILE=secure PURSUIT_SECURITY_DIR=/nonexistent " +
                 Bin("pursuit") + " status --domain 144 --wait 0.1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("names /nonexistent/ca.pem, which does not exist"), std::string::npos)
      << r.output;
  r = RunCommand("env PURSUIT_DDS_PROFILE=discovery-client PURSUIT_DISCOVERY_SERVER=10.0.0.1:x " +
                 Bin("pursuit") + " status --domain 144 --wait 0.1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("expected host[:port]"), std::string::npos) << r.output;
}

// Attaching to a domain whose services are missing: the error names the missing kinds and what
// DDS itself discovered, which tells a process that hears nobody from services that are not
// there. Domain 163.
TEST(CliBadInput, AttachingWithoutTheServicesSaysWhatDdsDiscovered) {
  const auto attach = [] {
    return RunCommand(Bin("pursuit") + " train " + SourceDir() +
                      "/deploy/experiments/head-tpm.yaml --attach --domain 163 --out " +
                      FreshDir("attach-nobody") +
                      " --set services.wait_for_services_s=2 --set eval.scenarios=[]");
  };
  auto r = attach();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no live simulator, perception, learner service on the domain after "
                          "2 s; DDS here discovered no other participant on the domain"),
            std::string::npos)
      << r.output;
  services::ChildProcess simulator({Bin("pursuit-simulator"), "--domain", "163"},
                                   FreshDir("attach") + "-simulator.log");
  WaitUntil([&] { return (r = attach()).output.find("pursuit-simulator") != std::string::npos; },
            60.0);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no live perception, learner service on the domain after 2 s; DDS here "
                          "discovered 1 other participant(s): pursuit-simulator"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace pursuit::testing
