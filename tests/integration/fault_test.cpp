// Faults while training (issue: training that survives): a simulator killed with SIGKILL in the
// middle of a run, and reproducibility of episodes however many simulators run them.
#include <gtest/gtest.h>

#include <signal.h>

#include <filesystem>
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

TEST(Faults, KilledSimulatorsEpisodesAreRerunAndEveryTransitionCountedOnce) {
  const std::string out = FreshDir("fault-kill");
  Services services("146", out + "-logs", 2);
  ChildProcess train({Bin("pursuit"), "train", kExperiment, "--attach", "--domain", "146", "--out",
                      out, "--set", "train.episodes=8", "--set", "eval.scenarios=[]",
                      // Long episodes: the kill lands while the victim is in the middle of one.
                      "--set", "scenarios.head/swing.episode_s=60"},
                     out + "-train.log");
  // Once the first simulator runs episodes, kill it without warning.
  const pid_t victim = services.processes[0].Pid();
  bool running = false;
  for (int i = 0; i < 100 && !running; ++i) {
    const auto status = RunCommand(Bin("pursuit") + " status --domain 146 --json --wait 0.3");
    const auto start = status.output.find('[');
    if (start == std::string::npos) continue;
    for (const auto& s : nlohmann::json::parse(status.output.substr(start))) {
      running = running || (s["pid"] == victim && s["counters"]["steps"].get<double>() > 0);
    }
  }
  ASSERT_TRUE(running) << "the simulator never started an episode";
  services.processes[0].Signal(SIGKILL);
  const auto rc = train.Wait(120.0);
  ASSERT_TRUE(rc.has_value());
  ASSERT_EQ(*rc, 0);
  const auto report = ReadJson(out + "/report.json");
  const auto& t = report["transitions"];
  EXPECT_EQ(report["episodes"], 8);
  EXPECT_EQ(report["env_steps"], 8 * 900);
  EXPECT_EQ(t["published"], 8 * 900);
  EXPECT_EQ(t["received_by_learners"], 8 * 900);
  EXPECT_EQ(t["duplicates_at_learners"], 0);
  EXPECT_GE(t["retried_attempts"], 1);  // the killed simulator's episodes ran again elsewhere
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
