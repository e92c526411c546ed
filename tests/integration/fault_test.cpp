// Faults while training (issue: training that survives): a simulator killed with SIGKILL or
// hung with SIGSTOP in the middle of a run, and reproducibility of episodes however many
// simulators run them; a simulator alive whose attempts all stall; a PPO run's steps lost with
// a killed simulator; a perception made again. Domains 146-149, 156, 190 and 232.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <thread>

#include "pursuit/services/child_process.hpp"
#include "test_support.hpp"

namespace pursuit::testing {
namespace {

using services::ChildProcess;

const std::string kExperiment = SourceDir() + "/deploy/experiments/head-tpm.yaml";

struct Services {
  std::vector<ChildProcess> processes;
  Services(const std::string& domain, const std::string& logs, int simulators) {
    std::filesystem::create_directories(logs);
    for (int i = 0; i < simulators; ++i) {
      processes.emplace_back(std::vector<std::string>{Bin("pursuit-simulator"), "--domain", domain,
                                                      "--slots", "2"},
                             logs + "/sim" + std::to_string(i) + ".log");
    }
    for (const char* s : {"pursuit-perception", "pursuit-learner", "pursuit-evaluator"}) {
      processes.emplace_back(std::vector<std::string>{Bin(s), "--domain", domain},
                             logs + "/" + s + ".log");
    }
  }
};

// Waits (up to 120 s) until a simulator on `domain` (the one with `pid`, when given) has
// stepped an episode, and returns its pid (0 if none did). Each status query listens 1.5 s: a
// fresh participant must discover the services before it hears their heartbeats (every
// 0.25 s). It used to listen 0.3 s: under the sanitizers, beside other tests, 220 s of such
// queries never saw the simulator step in one CI run.
pid_t SteppedSimulator(const std::string& domain, pid_t pid = 0) {
  pid_t stepped = 0;
  StatusUntil(
      domain, "--json",
      [&](const std::string& out) {
        const auto start = out.find('[');
        if (start == std::string::npos) return false;
        for (const auto& s : nlohmann::json::parse(out.substr(start))) {
          if (s["kind"] == "simulator" && (pid == 0 || s["pid"] == pid) &&
              s["counters"]["steps"].get<double>() > 0) {
            stepped = s["pid"].get<pid_t>();
          }
        }
        return stepped != 0;
      },
      120.0);
  return stepped;
}

// A run of `episodes` head episodes of `steps` steps (900: 60 s) that survived a fault with an
// attempt or more re-run: every step counted once, from its report.json.
void ExpectEveryStepOnceAfterARerun(const nlohmann::json& report, int episodes, int steps = 900) {
  const auto& t = report["transitions"];
  EXPECT_EQ(report["episodes"], episodes);
  EXPECT_EQ(report["env_steps"], episodes * steps);
  EXPECT_EQ(t["published"], episodes * steps);
  EXPECT_EQ(t["received_by_learners"], episodes * steps);
  EXPECT_EQ(t["duplicates_at_learners"], 0);
  EXPECT_GE(t["retried_attempts"], 1);  // the lost attempts ran again
}

TEST(Faults, KilledSimulatorsEpisodesAreRerunAndEveryTransitionCountedOnce) {
  const std::string out = FreshDir("fault-kill");
  std::filesystem::remove(out + "-train.log");  // read below; child logs are appended to
  Services services("146", out + "-logs", 2);
  ChildProcess train({Bin("pursuit"), "train", kExperiment, "--attach", "--domain", "146", "--out",
                      out, "--set", "train.episodes=8", "--set", "eval.scenarios=[]",
                      // Long episodes: the kill lands while the victim is in the middle of one.
                      // Of 60 s (900 steps), the 8 episodes were over 3 s after the start once
                      // the pipeline ran 6,000 steps/s, before the status query had seen the
                      // victim step (2026-12-24).
                      "--set", "scenarios.head/swing.episode_s=300"},
                     out + "-train.log");
  // Once the first simulator runs episodes, kill it without warning.
  const pid_t victim = services.processes[0].Pid();
  ASSERT_EQ(SteppedSimulator("146", victim), victim) << "the simulator never started an episode";
  const auto killed_at = std::chrono::system_clock::now();
  services.processes[0].Signal(SIGKILL);
  const auto rc = train.Wait(120.0);
  ASSERT_TRUE(rc.has_value());
  ASSERT_EQ(*rc, 0);
  const double detected = DetectedAfter(out + "-train.log", killed_at);
  std::printf("killed simulator dropped after %.2f s\n", detected);
  EXPECT_GT(detected, 0.0) << "the run never noticed the killed simulator";
  ExpectEveryStepOnceAfterARerun(ReadJson(out + "/report.json"), 8, 4500);
}

// A simulator stopped with SIGSTOP is hung, not dead: its heartbeats stop, so it is dropped and
// its episodes run on the other simulator with a new attempt number. Continued with SIGCONT, it
// finishes the steps it had in hand, and those late samples of the old attempts are dropped.
TEST(Faults, StoppedSimulatorsEpisodesAreRerunAndItsLateSamplesDropped) {
  const std::string out = FreshDir("fault-stop");
  std::filesystem::remove(out + "-train.log");  // read below; child logs are appended to
  Services services("190", out + "-logs", 2);
  // 8 episodes of 300 s (4,500 steps): still running well after the 4 s hang below. Of 60 s, 16
  // took about 2 s once the pipeline ran 7,000 steps/s (2026-12-24).
  ChildProcess train({Bin("pursuit"), "train", kExperiment, "--attach", "--domain", "190", "--out",
                      out, "--set", "train.episodes=8", "--set", "eval.scenarios=[]", "--set",
                      "scenarios.head/swing.episode_s=300"},
                     out + "-train.log");
  const pid_t victim = services.processes[0].Pid();
  ASSERT_EQ(SteppedSimulator("190", victim), victim) << "the simulator never started an episode";
  const auto stopped_at = std::chrono::system_clock::now();
  services.processes[0].Signal(SIGSTOP);
  // Hung for 4 s: past the 2 s of heartbeats after which it is dropped, short of the 10 s
  // participant lease after which DDS itself would forget it, and while the run goes on.
  std::this_thread::sleep_for(std::chrono::seconds(4));
  services.processes[0].Signal(SIGCONT);
  const auto rc = train.Wait(180.0);
  ASSERT_TRUE(rc.has_value());
  ASSERT_EQ(*rc, 0);
  const double detected = DetectedAfter(out + "-train.log", stopped_at);
  std::printf("stopped simulator dropped after %.2f s\n", detected);
  EXPECT_GT(detected, 0.0) << "the run never noticed the stopped simulator";
  const auto report = ReadJson(out + "/report.json");
  const auto& t = report["transitions"];
  ExpectEveryStepOnceAfterARerun(report, 8, 4500);
  // The old attempts' steps after SIGCONT, when any reach the runner before the simulator gets
  // a new episode, are dropped here (the simulator itself ignores actions of envs it no longer
  // runs); the exact counts above show that none was taken.
  std::printf("late samples of old attempts dropped: %d\n", t["late_samples_dropped"].get<int>());
  EXPECT_EQ(t["version_regressions"], 0);
}

// A perception that stops and is made again (as a service whose DDS Security handshake stalled
// is, services/handshake_recovery.hpp) costs its episodes in flight no lease: the runner re-runs
// at once the attempts whose rows came from the perception's writer, which left the domain, and
// the simulators send the rows they await again to the perception that matched since (the first
// rows of those new attempts were written while no perception was there). Without either, every
// env waited out its 15 s lease.
TEST(Faults, APerceptionMadeAgainCostsItsEpisodesNoLease) {
  const std::string out = FreshDir("fault-perception");
  std::filesystem::remove(out + "-train.log");
  Services services("156", out + "-logs", 2);
  // 8 episodes of 300 s (4,500 steps), so that the perception's stop lands mid-run (see the
  // test above).
  ChildProcess train({Bin("pursuit"), "train", kExperiment, "--attach", "--domain", "156", "--out",
                      out, "--set", "train.episodes=8", "--set", "eval.scenarios=[]", "--set",
                      "scenarios.head/swing.episode_s=300"},
                     out + "-train.log");
  ASSERT_NE(SteppedSimulator("156"), 0) << "no simulator started an episode";
  const auto stopped_at = std::chrono::system_clock::now();
  ChildProcess& perception = services.processes[2];  // after the 2 simulators
  perception.Signal(SIGTERM);
  const auto perception_rc = perception.Wait(10.0);
  ASSERT_TRUE(perception_rc.has_value()) << "perception did not stop on SIGTERM";
  ChildProcess again({Bin("pursuit-perception"), "--domain", "156"}, out + "-perception2.log");
  const auto rc = train.Wait(180.0);
  ASSERT_TRUE(rc.has_value());
  ASSERT_EQ(*rc, 0);
  // Re-run when the runner heard the writer leave, or, for an attempt none of whose rows had
  // reached the runner yet, when its first row came again from the new perception.
  const double left = DetectedAfter(out + "-train.log", stopped_at, " left the domain; ");
  const double start_lost = DetectedAfter(out + "-train.log", stopped_at, " the start was lost ");
  const double rerun =
      left < 0.0 ? start_lost : (start_lost < 0.0 ? left : std::min(left, start_lost));
  std::printf("attempts of the stopped perception re-run after %.2f s (writer left %.2f s, start "
              "lost %.2f s)\n", rerun, left, start_lost);
  EXPECT_GE(rerun, 0.0) << "the runner never re-ran the stopped perception's attempts";
  EXPECT_LT(rerun, 5.0);
  EXPECT_LT(DetectedAfter(out + "-train.log", stopped_at, " no sample for "), 0.0)
      << "an episode waited out its lease";
  const auto report = ReadJson(out + "/report.json");
  ExpectEveryStepOnceAfterARerun(report, 8, 4500);
  EXPECT_EQ(report["transitions"]["version_regressions"], 0);
}

// A simulator can be alive and still never deliver a sample: here no perception serves its
// frames (perception's --simulators names the other one). Its attempts expire without a sample,
// it is benched, and the run completes on the other simulator with every transition counted once.
// Episodes of 180 s (2,700 steps), enough that the served simulator is still busy when the
// silent one's second round of 1.5 s leases ends: 8 take it about 6 s; under AddressSanitizer,
// where a step costs several times more, 4 are enough. (Of 60 s, 4 were over in 3 s under
// AddressSanitizer once the pipeline ran faster: CI, 2026-12-24.)
#if defined(__SANITIZE_ADDRESS__)
constexpr int kUnservedRunEpisodes = 4;
#else
constexpr int kUnservedRunEpisodes = 8;
#endif

TEST(Faults, ASimulatorNeverHeardFromIsBenchedAndTheRunCompletesOnTheOther) {
  const std::string out = FreshDir("fault-unserved");
  const std::string logs = out + "-logs";
  std::filesystem::create_directories(logs);
  std::vector<ChildProcess> services;
  for (const char* id : {"simulator-served", "simulator-unserved"}) {
    services.emplace_back(std::vector<std::string>{Bin("pursuit-simulator"), "--domain", "149",
                                                   "--slots", "2", "--id", id},
                          logs + "/" + id + ".log");
  }
  services.emplace_back(std::vector<std::string>{Bin("pursuit-perception"), "--domain", "149",
                                                 "--simulators", "simulator-served"},
                        logs + "/perception.log");
  services.emplace_back(std::vector<std::string>{Bin("pursuit-learner"), "--domain", "149"},
                        logs + "/learner.log");
  const std::string train_log = out + "-train.log";
  std::filesystem::remove(train_log);
  ChildProcess train({Bin("pursuit"), "train", kExperiment, "--attach", "--domain", "149", "--out",
                      out, "--set", "train.episodes=" + std::to_string(kUnservedRunEpisodes),
                      "--set", "eval.scenarios=[]", "--set",
                      "services.lease_s=1.5", "--set", "scenarios.head/swing.episode_s=180"},
                     train_log);
  const auto rc = train.Wait(240.0);
  ASSERT_TRUE(rc.has_value()) << "the run did not end\n" << ReadText(train_log);
  ASSERT_EQ(*rc, 0) << ReadText(train_log);
  const auto report = ReadJson(out + "/report.json");
  const auto& t = report["transitions"];
  EXPECT_EQ(report["episodes"], kUnservedRunEpisodes);
  EXPECT_EQ(report["env_steps"], kUnservedRunEpisodes * 2700);
  EXPECT_EQ(t["published"], report["env_steps"]);
  EXPECT_EQ(t["received_by_learners"], report["env_steps"]);
  EXPECT_EQ(t["duplicates_at_learners"], 0);
  EXPECT_GE(t["retried_attempts"], 4);  // two silent rounds on both of its slots
  EXPECT_GE(t["benched_simulators"], 1);
  const std::string log = ReadText(train_log);
  EXPECT_NE(log.find("simulator simulator-unserved is alive but its last attempts stalled"),
            std::string::npos)
      << log;
  std::printf("%d attempts re-run, the silent simulator benched %d time(s)\n",
              t["retried_attempts"].get<int>(), t["benched_simulators"].get<int>());
}

// A PPO batch waits for the outcome of every step its learner acted. Steps acted for a killed
// simulator never get one: after 5 s without outcomes the learner updates without them, and
// report.json counts them (ppo_abandoned_steps), so the run ends with all its updates.
TEST(Faults, APpoRunLearnsOnWithoutTheStepsOfAKilledSimulatorAndCountsThem) {
  const std::string out = FreshDir("fault-ppo-kill");
  const std::string train_log = out + "-train.log";
  std::filesystem::remove(train_log);
  ChildProcess train({Bin("pursuit"), "train", SourceDir() + "/deploy/experiments/snake-direct.yaml",
                      "--restart-failed", "--domain", "232", "--out", out, "--set",
                      "eval.scenarios=[]", "--set", "services.simulators=2", "--set",
                      "services.slots=2", "--set", "ppo.iterations=40", "--set",
                      "ppo.timesteps_per_batch=256"},
                     train_log);
  const pid_t victim = SteppedSimulator("232");
  ASSERT_NE(victim, 0) << "no simulator stepped\n" << ReadText(train_log);
  ASSERT_EQ(kill(victim, SIGKILL), 0);
  const auto rc = train.Wait(240.0);
  ASSERT_TRUE(rc.has_value()) << "the run did not end\n" << ReadText(train_log);
  ASSERT_EQ(*rc, 0) << ReadText(train_log);
  const auto report = ReadJson(out + "/report.json");
  const auto& t = report["transitions"];
  EXPECT_EQ(report["ppo_iterations"], 40) << report.dump(1);
  EXPECT_EQ(t["received_by_learners"], t["published"]);
  EXPECT_EQ(t["duplicates_at_learners"], 0);
  EXPECT_GE(t["retried_attempts"], 1);
  EXPECT_GE(report["ppo_abandoned_steps"], 1) << report.dump(1);
  EXPECT_GE(report["ppo_expired_updates"], 1);
  // Each update learned from its batch less the steps abandoned in it.
  EXPECT_EQ(report["checkpoint"]["replay_transitions"].get<double>() +
                report["ppo_abandoned_steps"].get<double>(),
            40 * 256)
      << report.dump(1);
  std::printf("%d step(s) abandoned, %d update(s) made without them\n",
              report["ppo_abandoned_steps"].get<int>(), report["ppo_expired_updates"].get<int>());
}

nlohmann::json RewardsOfRun(const std::string& name, const std::string& domain, int simulators) {
  const std::string out = FreshDir(name);
  const auto r = RunCommand(Bin("pursuit") + " train " + kExperiment + " --out " + out +
                            " --domain " + domain + " --log-level warn --set train.episodes=6" +
                            " --set train.episodes_per_batch=1 --set eval.scenarios=[]" +
                            " --set services.simulators=" + std::to_string(simulators) +
                            " --set services.slots=1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return ReadJson(out + "/report.json")["episode_returns"];
}

TEST(Faults, SameRunSeedGivesSameEpisodesWithOneOrTwoSimulators) {
  const auto one = RewardsOfRun("repro-1", "147", 1);
  const auto two = RewardsOfRun("repro-2", "148", 2);
  ASSERT_EQ(one.size(), 6U);
  EXPECT_EQ(one, two);
}

}  // namespace
}  // namespace pursuit::testing
