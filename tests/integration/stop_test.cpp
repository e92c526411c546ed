// Stop means stop (issue: many envs, fast and steady): SIGINT in the training, in a periodic
// evaluation, in the final evaluation, in `pursuit eval` and in `pursuit probe` ends the command
// within 3 s with exit status 130, stops the services it started, and a run's report.json says it
// was interrupted and where. Domains 219-222 and 224.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>

#include "pursuit/services/child_process.hpp"
#include "test_support.hpp"

namespace pursuit::testing {
namespace {

using services::ChildProcess;

const std::string kExperiment = SourceDir() + "/deploy/experiments/head-tpm.yaml";

// Sends SIGINT once `ready` holds; the seconds until the command exited (its status in `rc`).
double SecondsToStop(ChildProcess& command, const std::function<bool()>& ready, int& rc) {
  EXPECT_TRUE(WaitUntil(ready, 120.0)) << "the phase to stop in never came";
  const auto signalled = std::chrono::steady_clock::now();
  command.Signal(SIGINT);
  const auto status = command.Wait(60.0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  rc = status.value_or(-1);
  return seconds;
}

bool LogHas(const std::string& log, const std::string& text) {
  return ReadText(log).find(text) != std::string::npos;
}

TEST(Stop, SigintInTheFinalEvaluationEndsTheRunWithin3Seconds) {
  const std::string out = FreshDir("stop-final-eval");
  std::filesystem::remove(out + "-train.log");
  ChildProcess train(
      {Bin("pursuit"), "train", kExperiment, "--out", out, "--domain", "219", "--log-level", "info",
       "--set", "train.episodes=4", "--set", "eval.episodes=400", "--set", "services.simulators=1"},
      out + "-train.log");
  int rc = 0;
  const double s = SecondsToStop(
      train, [&] { return LogHas(out + "-train.log", "evaluating "); }, rc);
  EXPECT_EQ(rc, 130) << ReadText(out + "-train.log");
  EXPECT_LT(s, 3.0) << ReadText(out + "-train.log");
  const auto report = ReadJson(out + "/report.json");
  EXPECT_EQ(report["interrupted"]["phase"], "final evaluation") << report.dump(1);
  EXPECT_TRUE(report["interrupted"].contains("evaluating")) << report.dump(1);
  EXPECT_EQ(report["episodes"], 4);  // what training recorded stays
}

TEST(Stop, SigintInTrainingEndsTheRunWithin3Seconds) {
  const std::string out = FreshDir("stop-training");
  std::filesystem::remove(out + "-train.log");
  ChildProcess train({Bin("pursuit"), "train", kExperiment, "--out", out, "--domain", "220",
                      "--log-level", "info", "--set", "train.episodes=400", "--set",
                      "train.episodes_per_batch=2", "--set", "services.simulators=1"},
                     out + "-train.log");
  int rc = 0;
  const double s = SecondsToStop(
      train, [&] { return std::filesystem::exists(out + "/metrics.csv"); }, rc);
  EXPECT_EQ(rc, 130) << ReadText(out + "-train.log");
  EXPECT_LT(s, 3.0) << ReadText(out + "-train.log");
  const auto report = ReadJson(out + "/report.json");
  EXPECT_EQ(report["interrupted"]["phase"], "training") << report.dump(1);
  EXPECT_LT(report["episodes"].get<int>(), 400);
}

TEST(Stop, SigintInAPeriodicEvaluationEndsTheRunWithin3Seconds) {
  const std::string out = FreshDir("stop-periodic-eval");
  std::filesystem::remove(out + "-train.log");
  // eval.every=2 evaluates the checkpoint after 2 episodes, 400 episodes long.
  ChildProcess train(
      {Bin("pursuit"), "train", SourceDir() + "/deploy/experiments/head-swing-wfnn.yaml", "--out",
       out, "--domain", "224", "--log-level", "info", "--set", "train.episodes=8", "--set",
       "train.episodes_per_batch=2", "--set", "eval.every=2", "--set", "eval.episodes=400", "--set",
       "services.simulators=1"},
      out + "-train.log");
  int rc = 0;
  const std::string evaluator_log = out + "/logs/evaluator.log";
  const double s = SecondsToStop(
      train,
      [&] {
        return std::filesystem::exists(evaluator_log) && LogHas(evaluator_log, "400 episodes");
      },
      rc);
  EXPECT_EQ(rc, 130) << ReadText(out + "-train.log");
  EXPECT_LT(s, 3.0) << ReadText(out + "-train.log");
  const auto report = ReadJson(out + "/report.json");
  EXPECT_EQ(report["interrupted"]["phase"], "periodic evaluation") << report.dump(1);
  EXPECT_EQ(report["episodes"], 2);  // what training recorded stays
}

TEST(Stop, SigintInPursuitEvalEndsItWithin3Seconds) {
  const std::string dir = FreshDir("stop-eval");
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/result.json";
  const std::string log = dir + "-eval.log";
  std::filesystem::remove(log);
  ChildProcess eval({Bin("pursuit"), "eval", "--policy", "tpm", "--scenario", "head/swing",
                     "--episodes", "400", "--out", out, "--domain", "221", "--log-level", "info"},
                    log);
  int rc = 0;
  // The services are up once the evaluator logs that it runs the request.
  const double s = SecondsToStop(
      eval,
      [&] {
        return std::filesystem::exists(out + ".logs/evaluator.log") &&
               LogHas(out + ".logs/evaluator.log", "tpm");
      },
      rc);
  EXPECT_EQ(rc, 130) << ReadText(log);
  EXPECT_LT(s, 3.0) << ReadText(log);
  EXPECT_FALSE(std::filesystem::exists(out));  // nothing half-written
}

TEST(Stop, SigintInPursuitProbeEndsItWithin3Seconds) {
  const std::string dir = FreshDir("stop-probe");
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/probe.json";
  const std::string log = dir + "-probe.log";
  std::filesystem::remove(log);
  // Attached to a domain with no evaluator, the probe waits for one (up to 30 s).
  ChildProcess probe({Bin("pursuit"), "probe", "--policy", "tpm", "--probe", "joint-position",
                      "--attach", "--domain", "222", "--out", out, "--log-level", "info"},
                     log);
  int rc = 0;
  const auto started = std::chrono::steady_clock::now();
  const double s = SecondsToStop(
      probe, [&] { return std::chrono::steady_clock::now() - started > std::chrono::seconds(2); },
      rc);
  EXPECT_EQ(rc, 130) << ReadText(log);
  EXPECT_LT(s, 3.0) << ReadText(log);
  EXPECT_NE(ReadText(log).find("nothing stored"), std::string::npos) << ReadText(log);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace pursuit::testing
