// Recovery of a WFNN run (and of a PPO run whose learner is killed) (issue: training that survives) from a learner killed while it writes a
// checkpoint, from a learner killed under `pursuit train --restart-failed`, and from a killed
// coordinator. After each the run completes with every committed transition received exactly
// once, and weight versions never go backwards; without --restart-failed the loss is a clear
// error. Domains 191-194 and 215.
#include <gtest/gtest.h>

#include <signal.h>
#include <stdlib.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>

#include "pursuit/core/checkpoint_store.hpp"
#include "pursuit/services/child_process.hpp"
#include "test_support.hpp"

namespace pursuit::testing {
namespace {

using services::ChildProcess;

const std::string kExperiment = SourceDir() + "/deploy/experiments/head-static-wfnn.yaml";
// 8 episodes of 450 steps in batches of 2, a checkpoint every 2 (with the experiment's
// train.sync_replay a periodic checkpoint waits for the end of a batch); a replay ratio of 10
// rather than the experiment's 300, so that a learner's debt stays short under the sanitizers.
const std::vector<std::string> kShort{"--log-level", "info",
                                      "--set",       "learner.replay_ratio=10",
                                      "--set",       "eval.scenarios=[]",
                                      "--set",       "train.episodes=8",
                                      "--set",       "train.episodes_per_batch=2",
                                      "--set",       "train.checkpoint_every=2",
                                      "--set",       "scenarios.head/static.episode_s=30"};

std::vector<std::string> TrainArgs(std::vector<std::string> head) {
  head.insert(head.end(), kShort.begin(), kShort.end());
  return head;
}

// The pid in a learner log's "learner-<host>-<pid> hosting ..." line (0: none yet).
pid_t LearnerPidInLog(const std::string& log) {
  const std::string text = ReadText(log);
  const auto hosting = text.find(" hosting ");
  if (hosting == std::string::npos) return 0;
  const auto dash = text.rfind('-', hosting);
  return static_cast<pid_t>(std::stol(text.substr(dash + 1, hosting - dash - 1)));
}

// A fresh run directory `name` and no train log of an earlier run (child logs are appended to,
// and the tests read them).
std::string FreshRun(const std::string& name) {
  const std::string out = FreshDir(name);
  std::filesystem::remove(out + "-train.log");
  return out;
}

// Once the local run in `out` has written its first checkpoint, kills its learner with SIGKILL;
// the learner's pid, or 0 if none was found. A checkpoint exists once the manifest lists it (the
// store writes its parts, the ledger among them, first): waiting for the ledger part alone could
// kill the learner before the manifest, leaving no checkpoint (one CI run).
pid_t KillLearnerAfterFirstCheckpoint(const std::string& out) {
  if (!WaitUntil([&] { return std::filesystem::exists(out + "/checkpoints/MANIFEST.json"); },
                 120.0)) {
    return 0;
  }
  const pid_t learner = LearnerPidInLog(out + "/logs/learner.log");
  if (learner > 0) ::kill(learner, SIGKILL);
  return learner;
}

// Waits up to `timeout_s` for `train`; the first time its log says an attempt got no sample for
// its lease, prints every service's status (counters) on `domain` while the stall lasts: the run
// stops its services when it gives up, and a stall seen twice under load in ~110 local runs of
// the PPO recovery test (2026-12-22) left nothing else to go on.
std::optional<int> WaitPrintingStatusOnAStall(ChildProcess& train, const std::string& log,
                                              const std::string& domain, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  bool printed = false;
  while (std::chrono::steady_clock::now() < until) {
    if (auto rc = train.Wait(1.0)) return rc;
    if (!printed && ReadText(log).find("no sample for") != std::string::npos) {
      printed = true;
      const auto status = RunCommand(Bin("pursuit") + " status --json --domain " + domain);
      std::printf("an attempt stalled; the services' status:\n%s\n", status.output.c_str());
    }
  }
  return train.Wait(0.0);
}

struct AttachedServices {
  std::vector<ChildProcess> processes;
  std::string domain;
  std::string logs;
  AttachedServices(const std::string& d, const std::string& log_dir) : domain(d), logs(log_dir) {
    std::filesystem::remove_all(logs);  // the tests read these logs
    std::filesystem::create_directories(logs);
    processes.emplace_back(std::vector<std::string>{Bin("pursuit-simulator"), "--domain", domain,
                                                    "--slots", "2"},
                           logs + "/simulator.log");
    processes.emplace_back(std::vector<std::string>{Bin("pursuit-perception"), "--domain", domain},
                           logs + "/perception.log");
  }
  // Starts a learner; `fault` sets PURSUIT_FAULT_CHECKPOINT_PAUSE for it alone.
  ChildProcess& StartLearner(const std::string& log, const std::string& fault = "") {
    if (!fault.empty()) ::setenv("PURSUIT_FAULT_CHECKPOINT_PAUSE", fault.c_str(), 1);
    processes.emplace_back(std::vector<std::string>{Bin("pursuit-learner"), "--domain", domain},
                           logs + "/" + log);
    ::unsetenv("PURSUIT_FAULT_CHECKPOINT_PAUSE");
    return processes.back();
  }
};

void ExpectEveryTransitionOnce(const nlohmann::json& report) {
  EXPECT_EQ(report["episodes"], 8);
  EXPECT_EQ(report["episode_returns"].size(), 8U);
  const auto& t = report["transitions"];
  EXPECT_EQ(t["committed_episodes"], 8);
  EXPECT_EQ(t["failed_episodes"], 0);
  EXPECT_EQ(t["sum_of_episode_lengths"], report["env_steps"]);
  EXPECT_EQ(t["published"], report["env_steps"]);
  EXPECT_EQ(t["received_by_learners"], report["env_steps"]);
  EXPECT_EQ(t["duplicates_at_learners"], 0);
  EXPECT_EQ(t["version_regressions"], 0);
  // The learner that finished holds every committed transition, none twice.
  EXPECT_EQ(report["checkpoint"]["replay_transitions"], report["env_steps"]);
}

TEST(Recovery, LearnerKilledWhileWritingACheckpointCostsOnlyTheEpisodesSinceThePreviousOne) {
  const std::string out = FreshRun("recover-learner");
  AttachedServices services("191", out + "-logs");
  ChildProcess& doomed = services.StartLearner("learner-1.log", "2:60");
  ChildProcess train(TrainArgs({Bin("pursuit"), "train", kExperiment, "--attach", "--domain",
                                "191", "--out", out}),
                     out + "-train.log");
  // Checkpoint 2 (after 4 episodes) pauses between its parts and its manifest: kill it there.
  ASSERT_TRUE(WaitUntil(
      [&] { return ReadText(out + "-logs/learner-1.log").find("checkpoint 2 pauses") !=
                   std::string::npos; },
      120.0))
      << ReadText(out + "-train.log");
  ASSERT_TRUE(std::filesystem::exists(out + "/checkpoints/ckpt-000002.learner"));
  EXPECT_EQ(core::CheckpointStore(out + "/checkpoints").Kept(), (std::vector<uint64_t>{1}));
  const pid_t dead = doomed.Pid();
  doomed.Signal(SIGKILL);
  // Whoever runs the services (systemd, a person) starts a new learner.
  services.StartLearner("learner-2.log");
  const auto rc = train.Wait(180.0);
  ASSERT_TRUE(rc.has_value()) << "the run did not finish";
  ASSERT_EQ(*rc, 0) << ReadText(out + "-train.log");
  const auto report = ReadJson(out + "/report.json");
  ExpectEveryTransitionOnce(report);
  ASSERT_EQ(report.value("resumes", nlohmann::json::array()).size(), 1U);
  const auto& resumed = report["resumes"][0];
  // The half-written checkpoint 2 has no manifest entry: the run went on from checkpoint 1.
  EXPECT_EQ(resumed["from_checkpoint_seq"], 1);
  EXPECT_EQ(resumed["identical"], true);
  EXPECT_NE(resumed["reason"].get<std::string>().find("left the domain"), std::string::npos);
  EXPECT_NE(ReadText(out + "-train.log").find(std::to_string(dead)), std::string::npos);
  // Its 2 episodes of the ledger, plus 6 this session.
  EXPECT_EQ(report["resumed"]["episodes_before"], 2);
  EXPECT_EQ(report["resumed"]["episodes_this_session"], 6);
}

TEST(Recovery, RestartFailedRestartsAKilledLearnerAndTheRunContinues) {
  const std::string out = FreshRun("recover-restart");
  ChildProcess train(TrainArgs({Bin("pursuit"), "train", kExperiment, "--restart-failed",
                                "--domain", "192", "--out", out, "--set", "services.simulators=1",
                                "--set", "services.slots=2"}),
                     out + "-train.log");
  ASSERT_GT(KillLearnerAfterFirstCheckpoint(out), 0) << ReadText(out + "-train.log");
  const auto rc = train.Wait(180.0);
  ASSERT_TRUE(rc.has_value()) << "the run did not finish";
  ASSERT_EQ(*rc, 0) << ReadText(out + "-train.log");
  const auto report = ReadJson(out + "/report.json");
  ExpectEveryTransitionOnce(report);
  ASSERT_EQ(report.value("restarted_services", nlohmann::json::array()).size(), 1U) << report.dump(1);
  EXPECT_EQ(report["restarted_services"][0], "learner (exit -9)");
  ASSERT_EQ(report.value("resumes", nlohmann::json::array()).size(), 1U);
  EXPECT_GE(report["resumes"][0]["from_checkpoint_seq"].get<int>(), 1);
}

TEST(Recovery, WithoutRestartFailedALostLearnerEndsTheRunWithTheResumeCommand) {
  const std::string out = FreshRun("recover-no-restart");
  ChildProcess train(TrainArgs({Bin("pursuit"), "train", kExperiment, "--domain", "194", "--out",
                                out, "--set", "services.simulators=1", "--set", "services.slots=2"}),
                     out + "-train.log");
  ASSERT_GT(KillLearnerAfterFirstCheckpoint(out), 0) << ReadText(out + "-train.log");
  const auto rc = train.Wait(120.0);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 1);
  const std::string log = ReadText(out + "-train.log");
  EXPECT_NE(log.find("left the domain"), std::string::npos) << log;
  EXPECT_NE(log.find("give --restart-failed to restart it; continue it with: pursuit train "
                     "--resume " + out),
            std::string::npos)
      << log;
  // What was recorded stays: the checkpoint the resume would start from.
  EXPECT_TRUE(std::filesystem::exists(out + "/checkpoints/MANIFEST.json"));
}

TEST(Recovery, APpoRunWhoseLearnerIsKilledContinuesFromItsLastCheckpoint) {
  const std::string out = FreshRun("recover-ppo");
  ChildProcess train({Bin("pursuit"), "train", SourceDir() + "/deploy/experiments/snake-direct.yaml",
                      "--restart-failed", "--domain", "215", "--out", out, "--log-level", "info",
                      "--set", "eval.scenarios=[]", "--set", "services.simulators=1", "--set",
                      "services.slots=2", "--set", "ppo.iterations=6", "--set",
                      "ppo.timesteps_per_batch=256", "--set", "train.checkpoint_every=2"},
                     out + "-train.log");
  ASSERT_GT(KillLearnerAfterFirstCheckpoint(out), 0) << ReadText(out + "-train.log");
  const auto rc = WaitPrintingStatusOnAStall(train, out + "-train.log", "215", 240.0);
  ASSERT_TRUE(rc.has_value()) << "the run did not finish";
  ASSERT_EQ(*rc, 0) << ReadText(out + "-train.log");
  const auto report = ReadJson(out + "/report.json");
  const auto& t = report["transitions"];
  EXPECT_EQ(t["received_by_learners"], t["published"]);
  EXPECT_EQ(t["duplicates_at_learners"], 0);
  EXPECT_EQ(t["version_regressions"], 0);
  // Every update once: the restarted learner went on from the checkpoint's update.
  EXPECT_EQ(report["ppo_iterations"], 6);
  // Every step of the 6 batches is learned from once, or abandoned: an update that expired
  // (outcomes that never came within 5 s) learned from fewer steps, and the learner logs how many
  // it went without. The log holds both learner processes; report.json's ppo_abandoned_steps
  // counts only the restarted one's. Seen twice (2026-12-20, 2026-12-22): at the start, the
  // runner saw an attempt's first row at step 1 and re-ran it at once, and the first learner
  // expired the 134 steps it had acted in the abandoned attempts.
  const std::string learner_log = ReadText(out + "/logs/learner.log");
  const std::regex expired_re(R"(outcomes of (\d+) step\(s\) never came)");
  int expired = 0;
  for (auto m = std::sregex_iterator(learner_log.begin(), learner_log.end(), expired_re);
       m != std::sregex_iterator(); ++m) {
    expired += std::stoi((*m)[1].str());
  }
  EXPECT_EQ(report["checkpoint"]["replay_transitions"].get<int>() + expired, 6 * 256)
      << "abandoned steps " << report.value("ppo_abandoned_steps", -1.0) << "\n"
      << report.dump(1) << "\n" << learner_log << ReadText(out + "-train.log");
  EXPECT_LE(report["ppo_abandoned_steps"].get<double>(), expired);
  if (expired > 0) std::printf("steps abandoned and logged: %d\n", expired);
  ASSERT_EQ(report.value("resumes", nlohmann::json::array()).size(), 1U) << report.dump(1);
  EXPECT_EQ(report["resumes"][0]["identical"], true);
  EXPECT_EQ(report["restarted_services"][0], "learner (exit -9)");
}

TEST(Recovery, KilledCoordinatorsRunIsResumedOnTheSameServices) {
  const std::string out = FreshRun("recover-coordinator");
  AttachedServices services("193", out + "-logs");
  services.StartLearner("learner.log");
  ChildProcess train(TrainArgs({Bin("pursuit"), "train", kExperiment, "--attach", "--domain",
                                "193", "--out", out}),
                     out + "-train.log");
  ASSERT_TRUE(WaitUntil(
      [&] { return std::filesystem::exists(out + "/checkpoints/ckpt-000002.ledger"); }, 120.0));
  train.Signal(SIGKILL);
  ASSERT_TRUE(train.Wait(10.0).has_value());
  ASSERT_FALSE(std::filesystem::exists(out + "/report.json"));
  const auto r = RunCommand(Bin("pursuit") + " train --resume " + out +
                            " --attach --domain 193 --log-level warn");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto report = ReadJson(out + "/report.json");
  ExpectEveryTransitionOnce(report);
  // The learner lived on with the dead coordinator's later transitions; the restore replaced
  // them with the checkpoint's, and its weight versions went on above its own.
  EXPECT_EQ(report["resumed"]["identical"], true);
  EXPECT_GE(report["resumed"]["from_checkpoint_seq"].get<int>(), 2);
}

}  // namespace
}  // namespace pursuit::testing
