// Hostile peers (issue 15, docs/hostile-peers.md): a rogue participant (rogue_peer.cpp) writes to
// every topic what the services must refuse while a training run goes on beside it. Every
// service keeps running, counts what it refused (`pursuit status`), stays within bounded memory,
// and the run gives the same returns, episode by episode, as the same run without the rogue.
// Domains 160-162.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <thread>

#include "pursuit/services/child_process.hpp"
#include "test_support.hpp"

namespace pursuit::testing {
namespace {

using services::ChildProcess;

const std::string kExperiment = SourceDir() + "/deploy/experiments/head-swing-wfnn.yaml";

// The run: WFNN learning on the head, 8 episodes of 90 steps in batches of 4, replayed at the
// batches' barriers, so that its returns depend on the seed only (cli_train_test.cpp). A short
// lease: an episode whose samples a flood crowded out of a reader's history runs again after 3 s.
const std::vector<std::string> kLearnerSettings{"--set", "learner.replay_ratio=100"};
const std::vector<std::string> kRunSettings{
    "--set", "learner.replay_ratio=100", "--set", "train.episodes=8",
    "--set", "train.sync_replay=true",   "--set", "eval.every=0",
    "--set", "eval.scenarios=[]",        "--set", "services.lease_s=3"};

// Resident memory of a process, MiB (/proc/<pid>/status VmRSS).
double ResidentMiB(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return -1.0;
}

// The growth allowed. Under AddressSanitizer (CI's second stage) every process also keeps up to
// 256 MiB of freed blocks in quarantine, and every block carries redzones: the bound is doubled,
// as stop_test.cpp doubles its time bound there.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kGrowthBoundMiB = 1024.0;
#else
constexpr double kGrowthBoundMiB = 512.0;
#endif

// The services of Services, in the order of its processes.
const std::vector<std::string> kServiceKinds{"simulator", "perception", "learner", "evaluator"};

struct Services {
  std::vector<ChildProcess> processes;
  std::map<pid_t, double> rss_before;  // MiB, at NoteMemory()

  void NoteMemory() {
    for (auto& p : processes) rss_before[p.Pid()] = ResidentMiB(p.Pid());
  }
  // Every service is still up, and grew by less than kGrowthBoundMiB since NoteMemory() (it is
  // printed).
  // The bound: a reader's 64 history slots each keep the largest payload they held (Fast DDS's
  // default memory policy), 6.3 MB for the rogue's 2,000-row frame batches.
  void ExpectRunningWithinBoundedMemory(const std::string& since) {
    for (auto& p : processes) {
      EXPECT_TRUE(p.Running());
      const double after = ResidentMiB(p.Pid());
      std::printf("pid %d: %.0f MiB before %s, %.0f MiB after\n", p.Pid(), rss_before[p.Pid()],
                  since.c_str(), after);
      EXPECT_LT(after, rss_before[p.Pid()] + kGrowthBoundMiB);
    }
  }

  Services(const std::string& domain, const std::string& logs) {
    std::filesystem::create_directories(logs);
    processes.emplace_back(
        std::vector<std::string>{Bin("pursuit-simulator"), "--domain", domain, "--slots", "2"},
        logs + "/simulator.log");
    processes.emplace_back(std::vector<std::string>{Bin("pursuit-perception"), "--domain", domain},
                           logs + "/perception.log");
    std::vector<std::string> learner{Bin("pursuit-learner"), "--domain", domain, "--experiment",
                                     kExperiment};
    learner.insert(learner.end(), kLearnerSettings.begin(), kLearnerSettings.end());
    processes.emplace_back(learner, logs + "/learner.log");
    processes.emplace_back(std::vector<std::string>{Bin("pursuit-evaluator"), "--domain", domain},
                           logs + "/evaluator.log");
  }
  ~Services() {
    std::vector<ChildProcess*> all;
    for (auto& p : processes) all.push_back(&p);
    services::StopAll(all);
  }
};

nlohmann::json Train(const std::string& domain, const std::string& out) {
  std::vector<std::string> argv{Bin("pursuit"), "train", kExperiment, "--attach", "--domain",
                                domain,         "--out", out,         "--log-level", "warn"};
  argv.insert(argv.end(), kRunSettings.begin(), kRunSettings.end());
  const auto r = RunCommand(ShellCommand(argv));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return ReadJson(out + "/report.json");
}

// The services listed by `pursuit status --json` (its JSON comes after any log lines).
nlohmann::json StatusList(const std::string& status_out) {
  const auto start = status_out.find("[\n");
  if (start == std::string::npos) return nlohmann::json::array();
  return nlohmann::json::parse(status_out.substr(start));
}

// Every service of `kind` on the domain, from `pursuit status --json`.
std::vector<nlohmann::json> StatusOf(const std::string& domain, const std::string& kind) {
  std::vector<nlohmann::json> found;
  StatusUntil(
      domain, "--json",
      [&](const std::string& out) {
        found.clear();
        for (const auto& s : StatusList(out)) {
          if (s["kind"] == kind) found.push_back(s);
        }
        return !found.empty();
      },
      60.0);
  return found;
}

double Counter(const nlohmann::json& status, const std::string& name) {
  return status["counters"].value(name, -1.0);
}

TEST(HostilePeers, ARunBesideARogueGivesTheSameReturnsAndEveryServiceCountsWhatItRefused) {
  nlohmann::json quiet;
  {
    Services services("160", FreshDir("hostile-quiet") + "-logs");
    quiet = Train("160", FreshDir("hostile-quiet"));
  }
  ASSERT_EQ(quiet["episode_returns"].size(), 8U);

  const std::string out = FreshDir("hostile-rogue");
  Services services("161", out + "-logs");
  ASSERT_FALSE(StatusOf("161", "learner").empty()) << "the services did not come up";
  services.NoteMemory();
  ChildProcess rogue({Bin("pursuit_rogue_peer"), "--domain", "161", "--seconds", "600"},
                     out + "-rogue.log");
  std::this_thread::sleep_for(std::chrono::seconds(2));  // the rogue at work before the run
  const auto report = Train("161", out);

  // The same returns, episode by episode, and every transition counted once.
  EXPECT_EQ(report["episode_returns"], quiet["episode_returns"]);
  const auto& t = report["transitions"];
  EXPECT_EQ(t["published"], t["received_by_learners"]);
  EXPECT_EQ(t["duplicates_at_learners"], 0);
  std::printf("runner: %s\n", t.dump().c_str());
  EXPECT_GT(t["refused_rows"].get<double>() + t["late_samples_dropped"].get<double>() +
                t["duplicates_dropped"].get<double>(),
            0.0);

  // Every service is still up (checked first: a service missing below is then either dead or
  // unheard), and counted what it refused.
  services.ExpectRunningWithinBoundedMemory("the rogue");
  const auto simulator = StatusOf("161", "simulator");
  const auto perception = StatusOf("161", "perception");
  const auto learner = StatusOf("161", "learner");
  ASSERT_EQ(perception.size(), 1U);
  ASSERT_EQ(learner.size(), 1U);
  ASSERT_FALSE(StatusOf("161", "evaluator").empty());
  for (const auto& s : simulator) {
    if (s["schema_ok"] == false) continue;
    std::printf("simulator: %s\n", s["counters"].dump().c_str());
    EXPECT_GT(Counter(s, "stale_actions"), 0);
    EXPECT_GT(Counter(s, "failed_commands"), 0);  // no such slot, no such scenario
    EXPECT_GT(Counter(s, "refused_commands"), 0);
    EXPECT_GT(Counter(s, "refused_action_batches"), 0);
  }
  // Asked for apart from the others: a status query has room for a bounded number of peers
  // (PeerDirectory::kMaxPeers, its reader's instance limit) and the rogue floods new service ids,
  // so one query can miss the foreign simulator (a CI run listed the real one only). Each query
  // starts afresh.
  bool foreign_listed = false;
  StatusUntil(
      "161", "--json",
      [&](const std::string& status_out) {
        for (const auto& s : StatusList(status_out)) {
          if (s["kind"] == "simulator" && s["schema_ok"] == false) foreign_listed = true;
        }
        return foreign_listed;
      },
      60.0);
  EXPECT_TRUE(foreign_listed) << "the rogue's simulator of a foreign schema was not listed";
  std::printf("perception: %s\n", perception[0]["counters"].dump().c_str());
  EXPECT_GT(Counter(perception[0], "refused_frames"), 0);
  EXPECT_GT(Counter(perception[0], "out_of_order_frames"), 0);
  EXPECT_GT(Counter(perception[0], "foreign_frames"), 0);
  EXPECT_GT(Counter(perception[0], "refused_batches"), 0);
  EXPECT_GT(Counter(perception[0], "refused_routes"), 0);
  std::printf("learner: %s\n", learner[0]["counters"].dump().c_str());
  EXPECT_GT(Counter(learner[0], "refused_observations"), 0);
  EXPECT_GT(Counter(learner[0], "out_of_order_observations"), 0);
  EXPECT_GT(Counter(learner[0], "refused_transitions"), 0);
  EXPECT_GT(Counter(learner[0], "refused_commands"), 0);
  EXPECT_GT(Counter(learner[0], "refused_batches"), 0);
  rogue.Stop();
}

// A flood: the rogue with no pause between its rounds, announcing a new service in each. The
// services' memory stays bounded, and a run started after it completes.
TEST(HostilePeers, AFloodLeavesTheServicesRunningWithinBoundedMemory) {
  const std::string out = FreshDir("hostile-flood");
  Services services("162", out + "-logs");
  ASSERT_FALSE(StatusOf("162", "learner").empty()) << "the services did not come up";
  services.NoteMemory();
  const auto flood = RunCommand(ShellCommand(
      {Bin("pursuit_rogue_peer"), "--domain", "162", "--seconds", "15", "--flood"}));
  ASSERT_EQ(flood.exit_code, 0) << flood.output;
  std::printf("the flood: %s", flood.output.c_str());
  const auto flood_ended = std::chrono::steady_clock::now();
  services.ExpectRunningWithinBoundedMemory("the flood");
  // Every service is heard again by a participant that joins after the flood, as a user's next
  // command is: each `pursuit status` that StatusUntil runs is a new participant, tried for up
  // to 60 s. The run below waits 30 s for its services. In one CI run under AddressSanitizer
  // (2026-12-25) it started at once and did not discover the learner in those 30 s, though the
  // learner ran; 22 runs here did not repeat it (docs/hostile-peers.md). A service not heard in
  // 60 s fails here, and its threads' stacks are written beside its log.
  std::set<std::string> heard;
  StatusUntil(
      "162", "--json",
      [&](const std::string& status_out) {
        heard.clear();
        for (const auto& s : StatusList(status_out)) {
          if (s["schema_ok"] == true) heard.insert(s["kind"].get<std::string>());
        }
        return std::all_of(kServiceKinds.begin(), kServiceKinds.end(),
                           [&](const std::string& k) { return heard.count(k) != 0; });
      },
      60.0);
  bool all_heard = true;
  for (size_t i = 0; i < kServiceKinds.size(); ++i) {
    if (heard.count(kServiceKinds[i]) != 0) continue;
    all_heard = false;
    const std::string stacks = out + "-logs/" + kServiceKinds[i] + "-stacks.txt";
    RunCommand("gdb -p " + std::to_string(services.processes[i].Pid()) +
               " -batch -ex 'thread apply all bt' > " + stacks + " 2>&1");
    ADD_FAILURE() << "the " << kServiceKinds[i] << " was not heard within 60 s of the flood; its "
                  << "threads: " << stacks;
  }
  if (!all_heard) return;
  const std::chrono::duration<double> heard_after = std::chrono::steady_clock::now() - flood_ended;
  std::printf("every service heard again %.1f s after the flood\n", heard_after.count());
  const auto report = Train("162", out);
  EXPECT_EQ(report["episodes"], 8);
}

}  // namespace
}  // namespace pursuit::testing
