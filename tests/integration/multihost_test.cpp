// Runs across hosts (issue: beyond one machine). Three "hosts" are Linux network namespaces
// joined by veth links to a bridge (netns_lab.sh): `ctl` runs the learner, the evaluator and the
// coordinator (`pursuit train --attach`); `sima` and `simb` each run a simulator and a perception
// that serves only that host's simulator. Every process uses a DDS profile without shared memory,
// so all traffic between hosts is UDP through the bridge. Domains 229-231. Needs root; skips
// with a message where namespaces cannot be made.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <thread>

#include "pursuit/services/child_process.hpp"
#include "test_support.hpp"

namespace pursuit::testing {
namespace {

using services::ChildProcess;

const std::string kLab = SourceDir() + "/tests/integration/netns_lab.sh";
const std::string kExperiment = SourceDir() + "/deploy/experiments/head-tpm.yaml";
constexpr int kEpisodes = 8;
constexpr int kStepsPerEpisode = 180;  // head/swing, 12 s at 15 Hz

// ChildProcess takes a path, not a name to look up.
std::string IpCommand() {
  static const std::string path = [] {
    std::string p = RunCommand("command -v ip").output;
    while (!p.empty() && (p.back() == '\n' || p.back() == ' ')) p.pop_back();
    return p.empty() ? std::string("/usr/sbin/ip") : p;
  }();
  return path;
}

// The namespaces of one test, removed (with every process in them) when it ends.
class Lab {
 public:
  Lab(const std::string& name, const std::string& subnet)
      : prefix_("pt" + std::to_string(::getpid() % 100000) + name), subnet_(subnet) {
    const auto probe = RunCommand("ip netns add " + prefix_ + "-probe && ip netns del " +
                                  prefix_ + "-probe");
    if (probe.exit_code != 0) {
      skip_ = "cannot create network namespaces here (needs root and iproute2): " + probe.output;
      return;
    }
    const auto up = RunCommand(kLab + " up " + prefix_ + " " + subnet + " ctl sima simb");
    if (up.exit_code != 0) skip_ = "netns_lab.sh up failed: " + up.output;
  }
  ~Lab() {
    processes_.clear();  // SIGTERM, then SIGKILL, while their links are still there
    RunCommand(kLab + " down " + prefix_);
  }
  const std::string& SkipReason() const { return skip_; }
  std::string Address(const std::string& host) const {
    return subnet_ + (host == "ctl" ? ".1" : host == "sima" ? ".2" : ".3");
  }
  std::string Namespace(const std::string& host) const { return prefix_ + "-" + host; }

  // argv run on `host` with `env` (NAME=value ...) added to its environment.
  std::vector<std::string> On(const std::string& host, const std::vector<std::string>& env,
                              const std::vector<std::string>& argv) const {
    std::vector<std::string> full{IpCommand(), "netns", "exec", Namespace(host), "/usr/bin/env"};
    full.insert(full.end(), env.begin(), env.end());
    full.insert(full.end(), argv.begin(), argv.end());
    return full;
  }
  ChildProcess& Start(const std::string& host, const std::vector<std::string>& env,
                      const std::vector<std::string>& argv, const std::string& log) {
    processes_.emplace_back(On(host, env, argv), log);
    return processes_.back();
  }
  void Multicast(bool on) { RunCommand(kLab + " multicast " + prefix_ + (on ? " on" : " off")); }
  CommandResult Cut(const std::string& host) { return RunCommand(kLab + " cut " + prefix_ + " " + host); }

 private:
  std::string prefix_;
  std::string subnet_;
  std::string skip_;
  std::deque<ChildProcess> processes_;
};

// One counter of the services of `kind` that `pursuit status` on host ctl sees on `domain`, by id.
std::map<std::string, double> CounterByService(const Lab& lab, const std::vector<std::string>& env,
                                               const std::string& domain, const std::string& kind,
                                               const std::string& counter) {
  const auto r = RunCommand(ShellCommand(lab.On("ctl", env,
                                          {Bin("pursuit"), "status", "--domain", domain, "--json",
                                           "--wait", "1.5"})));
  std::map<std::string, double> steps;
  const auto start = r.output.find('[');
  if (start == std::string::npos) return steps;
  for (const auto& s : nlohmann::json::parse(r.output.substr(start), nullptr, false)) {
    if (s.is_object() && s["kind"] == kind) {
      steps[s["service_id"].get<std::string>()] = s["counters"][counter].get<double>();
    }
  }
  return steps;
}

// The simulators on `domain`, by id, with their steps.
std::map<std::string, double> SimulatorSteps(const Lab& lab, const std::vector<std::string>& env,
                                             const std::string& domain) {
  return CounterByService(lab, env, domain, "simulator", "steps");
}

// Simulator and perception on both simulator hosts, learner and evaluator on ctl.
void StartServices(Lab& lab, const std::vector<std::string>& env, const std::string& domain,
                   const std::string& logs) {
  std::filesystem::create_directories(logs);
  for (const std::string host : {"sima", "simb"}) {
    lab.Start(host, env,
              {Bin("pursuit-simulator"), "--domain", domain, "--slots", "2", "--id",
               "simulator-" + host},
              logs + "/simulator-" + host + ".log");
    lab.Start(host, env,
              {Bin("pursuit-perception"), "--domain", domain, "--simulators",
               "simulator-" + host, "--id", "perception-" + host},
              logs + "/perception-" + host + ".log");
  }
  for (const char* s : {"pursuit-learner", "pursuit-evaluator"}) {
    lab.Start("ctl", env, {Bin(s), "--domain", domain}, logs + "/" + s + ".log");
  }
}

// Waits until ctl sees both simulators (discovery across the bridge), up to 60 s.
bool BothSimulatorsSeen(const Lab& lab, const std::vector<std::string>& env,
                        const std::string& domain) {
  return WaitUntil([&] { return SimulatorSteps(lab, env, domain).size() == 2; }, 60.0);
}

std::vector<std::string> TrainArgs(const std::string& domain, const std::string& out,
                                   std::vector<std::string> extra) {
  std::vector<std::string> argv{Bin("pursuit"), "train", kExperiment, "--attach", "--domain",
                                domain, "--out", out, "--set",
                                "train.episodes=" + std::to_string(kEpisodes), "--set",
                                "eval.scenarios=[]"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

// Every transition of every episode (of `steps_per_episode` steps) committed once.
void ExpectExactlyOnce(const nlohmann::json& report, int steps_per_episode = kStepsPerEpisode) {
  const auto& t = report["transitions"];
  EXPECT_EQ(report["episodes"], kEpisodes);
  EXPECT_EQ(report["env_steps"], kEpisodes * steps_per_episode);
  EXPECT_EQ(t["published"], kEpisodes * steps_per_episode);
  EXPECT_EQ(t["received_by_learners"], kEpisodes * steps_per_episode);
  EXPECT_EQ(t["duplicates_at_learners"], 0);
  EXPECT_EQ(t["failed_episodes"], 0);
}

// Trains on `domain` from ctl and checks that both simulator hosts stepped.
void TrainUsingBothHosts(Lab& lab, const std::vector<std::string>& env, const std::string& domain,
                         const std::string& out) {
  ASSERT_TRUE(BothSimulatorsSeen(lab, env, domain)) << "ctl never saw both simulator hosts";
  const auto start = std::chrono::steady_clock::now();
  auto& train = lab.Start("ctl", env, TrainArgs(domain, out, {}), out + "-train.log");
  const auto rc = train.Wait(240.0);
  ASSERT_TRUE(rc.has_value()) << ReadText(out + "-train.log");
  ASSERT_EQ(*rc, 0) << ReadText(out + "-train.log");
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto report = ReadJson(out + "/report.json");
  ExpectExactlyOnce(report);
  const auto steps = SimulatorSteps(lab, env, domain);
  std::printf("%d episodes in %.1f s across hosts; steps by simulator:", kEpisodes, wall);
  for (const auto& [id, n] : steps) std::printf(" %s %.0f", id.c_str(), n);
  std::printf("\n");
  ASSERT_EQ(steps.size(), 2u);
  for (const auto& [id, n] : steps) EXPECT_GT(n, 0) << id << " ran no step";
  // Each perception processed its own host's frames only: a frame per step, and one more per
  // episode start (the reset), never the other host's.
  auto frames = CounterByService(lab, env, domain, "perception", "frames");
  for (const std::string host : {"sima", "simb"}) {
    const double own = steps.at("simulator-" + host);
    std::printf("perception-%s: %.0f frames for its simulator's %.0f steps\n", host.c_str(),
                frames["perception-" + host], own);
    EXPECT_GE(frames["perception-" + host], own);
    EXPECT_LE(frames["perception-" + host], own + kEpisodes * 2);
  }
}

TEST(MultiHost, ARunUsesTheSimulatorsOfBothHostsOverUdp) {
  Lab lab("u", "10.77.1");
  if (!lab.SkipReason().empty()) GTEST_SKIP() << lab.SkipReason();
  const std::string out = FreshDir("multihost-udp");
  const std::vector<std::string> env{"PURSUIT_DDS_PROFILE=udp"};
  StartServices(lab, env, "229", out + "-logs");
  TrainUsingBothHosts(lab, env, "229", out);
}

TEST(MultiHost, WithMulticastBlockedADiscoveryServerJoinsTheHosts) {
  Lab lab("d", "10.77.2");
  if (!lab.SkipReason().empty()) GTEST_SKIP() << lab.SkipReason();
  const std::string out = FreshDir("multihost-discovery");
  lab.Multicast(false);
  // First, that the block is real: over plain UDP discovery, ctl finds no simulator.
  {
    const std::vector<std::string> udp{"PURSUIT_DDS_PROFILE=udp"};
    std::filesystem::create_directories(out + "-logs");
    auto& sim = lab.Start("sima", udp,
                          {Bin("pursuit-simulator"), "--domain", "230", "--id", "simulator-probe"},
                          out + "-logs/probe.log");
    std::this_thread::sleep_for(std::chrono::seconds(2));
    EXPECT_TRUE(SimulatorSteps(lab, udp, "230").empty())
        << "multicast still crosses the bridge: this test would prove nothing";
    sim.Signal(SIGTERM);
    sim.Wait(10.0);
  }
  lab.Start("ctl", {},
            {"fast-discovery-server", "-i", "0", "-l", lab.Address("ctl"), "-p", "11811"},
            out + "-logs/discovery-server.log");
  const std::vector<std::string> env{"PURSUIT_DDS_PROFILE=discovery-client",
                                     "PURSUIT_DISCOVERY_SERVER=" + lab.Address("ctl") + ":11811"};
  StartServices(lab, env, "230", out + "-logs");
  TrainUsingBothHosts(lab, env, "230", out);
}

TEST(MultiHost, ACutLinkToOneSimulatorHostIsSurvivedAndEveryTransitionCountedOnce) {
  Lab lab("c", "10.77.3");
  if (!lab.SkipReason().empty()) GTEST_SKIP() << lab.SkipReason();
  const std::string out = FreshDir("multihost-cut");
  std::filesystem::remove(out + "-train.log");
  const std::vector<std::string> env{"PURSUIT_DDS_PROFILE=udp"};
  StartServices(lab, env, "231", out + "-logs");
  ASSERT_TRUE(BothSimulatorsSeen(lab, env, "231")) << "ctl never saw both simulator hosts";
  // Long episodes (1,800 steps, 2-4 s each here), so that the cut lands in the middle of one:
  // with 30 s ones the run was sometimes over before the status query saw simulator-sima step.
  constexpr int kEpisodeS = 120;
  auto& train = lab.Start("ctl", env,
                          TrainArgs("231", out,
                                    {"--set", "scenarios.head/swing.episode_s=" +
                                                  std::to_string(kEpisodeS)}),
                          out + "-train.log");
  ASSERT_TRUE(WaitUntil([&] { return SimulatorSteps(lab, env, "231")["simulator-sima"] > 0; },
                        120.0))
      << "simulator-sima never stepped";
  const auto cut_at = std::chrono::system_clock::now();
  const auto cut = lab.Cut("sima");
  ASSERT_EQ(cut.exit_code, 0) << cut.output;
  const auto rc = train.Wait(300.0);
  ASSERT_TRUE(rc.has_value()) << ReadText(out + "-train.log");
  ASSERT_EQ(*rc, 0) << ReadText(out + "-train.log");
  const double detected = DetectedAfter(out + "-train.log", cut_at);
  std::printf("cut link detected after %.2f s\n", detected);
  EXPECT_GT(detected, 0.0) << "the run never noticed the cut host";
  const auto report = ReadJson(out + "/report.json");
  ExpectExactlyOnce(report, kEpisodeS * 15);
  EXPECT_GE(report["transitions"]["retried_attempts"], 1);  // the cut host's episodes ran again on the other
}

}  // namespace
}  // namespace pursuit::testing
