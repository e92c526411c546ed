// Stop means stop (issue: many envs, fast and steady): SIGINT in the training, in a periodic
// evaluation, in the final evaluation, in `pursuit eval` and in `pursuit probe` ends the command
// within 3 s with exit status 130, stops the services it started, and a run's report.json says it
// was interrupted and where; a second signal ends it at once; and in the last checkpoint and at
// start-up. Domains 219-222, 224, 225, 164 and 165.
//
// The 3 s bound is the contract of the shipped build. CI runs these tests again in the asan preset
// (Debug, -O0, AddressSanitizer), where every process, its DDS teardown included, runs several
// times slower: there the bound is doubled.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "pursuit/services/child_process.hpp"
#include "test_support.hpp"

namespace pursuit::testing {
namespace {

using services::ChildProcess;

const std::string kExperiment = SourceDir() + "/deploy/experiments/head-tpm.yaml";

#if defined(__SANITIZE_ADDRESS__)
constexpr double kStopWithinS = 6.0;
#else
constexpr double kStopWithinS = 3.0;
#endif

// Sends SIGINT once `ready` holds (`signals` times, 50 ms apart); the seconds from the first
// signal until the command exited (its status in `rc`).
double SecondsToStop(ChildProcess& command, const std::function<bool()>& ready, int& rc,
                     int signals = 1) {
  EXPECT_TRUE(WaitUntil(ready, 120.0)) << "the phase to stop in never came";
  const auto signalled = std::chrono::steady_clock::now();
  for (int i = 0; i < signals; ++i) {
    if (i > 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    command.Signal(SIGINT);
  }
  const auto status = command.Wait(60.0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  rc = status.value_or(-1);
  std::printf("stopped %.2f s after the signal (bound %.0f s)\n", seconds, kStopWithinS);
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
  EXPECT_LT(s, kStopWithinS) << ReadText(out + "-train.log");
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
  EXPECT_LT(s, kStopWithinS) << ReadText(out + "-train.log");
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
  EXPECT_LT(s, kStopWithinS) << ReadText(out + "-train.log");
  const auto report = ReadJson(out + "/report.json");
  EXPECT_EQ(report["interrupted"]["phase"], "periodic evaluation") << report.dump(1);
  EXPECT_EQ(report["episodes"], 2);  // what training recorded stays
}

// A learner with a large replay debt at the end (replay ratio 1,000, 100 hidden units, trained in
// the background): the last checkpoint waits for it to be paid, for about 10 s. A stop there gives
// up waiting.
TEST(Stop, SigintInTheLastCheckpointEndsTheRunWithin3Seconds) {
  const std::string out = FreshDir("stop-last-checkpoint");
  std::filesystem::remove(out + "-train.log");
  ChildProcess train(
      {Bin("pursuit"), "train", SourceDir() + "/deploy/experiments/head-swing-wfnn.yaml", "--out",
       out, "--domain", "164", "--log-level", "info", "--set", "train.episodes=8", "--set",
       "train.episodes_per_batch=4", "--set", "train.sync_replay=false", "--set",
       "learner.replay_ratio=1000", "--set", "learner.wfnn.hidden=100", "--set", "eval.every=0", "--set", "services.simulators=1"},
      out + "-train.log");
  int rc = 0;
  const double s = SecondsToStop(
      train, [&] { return LogHas(out + "-train.log", "writing the last checkpoint"); }, rc);
  EXPECT_EQ(rc, 130) << ReadText(out + "-train.log");
  EXPECT_LT(s, kStopWithinS) << ReadText(out + "-train.log");
  const auto report = ReadJson(out + "/report.json");
  EXPECT_EQ(report["interrupted"]["phase"], "last checkpoint") << report.dump(1);
  EXPECT_EQ(report["episodes"], 8);  // what training recorded stays
  EXPECT_TRUE(report.contains("checkpoint_error")) << report.dump(1);  // and why none is listed
}

// Before any service is up: `--attach` to a domain with none waits for them.
TEST(Stop, SigintInStartUpEndsTheRunWithin3Seconds) {
  const std::string out = FreshDir("stop-start-up");
  std::filesystem::remove(out + "-train.log");
  ChildProcess train({Bin("pursuit"), "train", kExperiment, "--attach", "--out", out, "--domain",
                      "165", "--log-level", "info"},
                     out + "-train.log");
  int rc = 0;
  const double s = SecondsToStop(
      train, [&] { return LogHas(out + "-train.log", "waiting for the "); }, rc);
  EXPECT_EQ(rc, 130) << ReadText(out + "-train.log");
  EXPECT_LT(s, kStopWithinS) << ReadText(out + "-train.log");
  EXPECT_NE(ReadText(out + "-train.log").find("nothing was trained"), std::string::npos)
      << ReadText(out + "-train.log");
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
  EXPECT_LT(s, kStopWithinS) << ReadText(log);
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
  EXPECT_LT(s, kStopWithinS) << ReadText(log);
  EXPECT_NE(ReadText(log).find("nothing stored"), std::string::npos) << ReadText(log);
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Pids of the processes whose command line holds `--domain <domain>` (the services a command
// started on its private domain).
std::vector<int> ProcessesOnDomain(const std::string& domain) {
  std::vector<int> pids;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = ReadText(entry.path().string() + "/cmdline");
    for (auto& c : cmdline) c = c == '\0' ? ' ' : c;
    if (cmdline.find("--domain " + domain + " ") != std::string::npos) pids.push_back(std::stoi(name));
  }
  return pids;
}

TEST(Stop, ASecondSigintEndsTheRunAtOnceAndItsServicesWithIt) {
  const std::string out = FreshDir("stop-twice");
  std::filesystem::remove(out + "-train.log");
  ChildProcess train({Bin("pursuit"), "train", kExperiment, "--out", out, "--domain", "225",
                      "--log-level", "info", "--set", "train.episodes=400", "--set",
                      "train.episodes_per_batch=2", "--set", "services.simulators=1"},
                     out + "-train.log");
  int rc = 0;
  const double s = SecondsToStop(
      train, [&] { return std::filesystem::exists(out + "/metrics.csv"); }, rc, /*signals=*/2);
  EXPECT_EQ(rc, 130) << ReadText(out + "-train.log");
  EXPECT_LT(s, kStopWithinS / 3.0) << ReadText(out + "-train.log");
  EXPECT_NE(ReadText(out + "-train.log").find("second signal"), std::string::npos);
  // The services end with their parent (they are told by PR_SET_PDEATHSIG).
  EXPECT_TRUE(WaitUntil([] { return ProcessesOnDomain("225").empty(); }, kStopWithinS))
      << ProcessesOnDomain("225").size() << " service process(es) still on domain 225";
  // What was written is whole: metrics.csv is written a line at a time and ends with one.
  const std::string metrics = ReadText(out + "/metrics.csv");
  ASSERT_FALSE(metrics.empty());
  EXPECT_EQ(metrics.back(), '\n');
}

}  // namespace
}  // namespace pursuit::testing
