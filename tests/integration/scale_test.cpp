// Many envs, fast and steady (issue 14). More envs than Fast DDS's default resource limits allow
// (10 instances per topic): 16 envs on 4 simulator processes run a training run with no stalled
// episode and none run again (domain 216). Request after request: the same evaluation sent ten
// times in a row to the same services gets the same answer each time, none waiting out a lease
// (before the batched hot path, a second request could crawl for minutes; domain 223). The long
// version, with timings, is tests/bench/eval_soak_bench.cpp.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <algorithm>
#include <atomic>
#include <vector>

#include "../bench/process_cpu.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/core/seeding.hpp"
#include "pursuit/services/child_process.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/episode_runner.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/services/topics.hpp"
#include "test_support.hpp"

namespace pursuit::testing {
namespace {

TEST(Scale, SixteenEnvsOnFourSimulatorsRunWithoutAStall) {
  const std::string out = FreshDir("scale-16");
  const auto r = RunCommand(
      Bin("pursuit") + " train " + SourceDir() + "/deploy/experiments/head-tpm.yaml --out " + out +
      " --domain 216 --log-level warn --set services.simulators=4 --set services.slots=4"
      " --set train.episodes=32 --set train.episodes_per_batch=16 --set eval.scenarios=[]"
      " --set scenarios.head/swing.episode_s=10");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto report = ReadJson(out + "/report.json");
  const auto& t = report["transitions"];
  EXPECT_EQ(t["committed_episodes"], 32);
  EXPECT_EQ(t["failed_episodes"], 0);
  // A stalled env's episode would have been re-run elsewhere after its lease.
  EXPECT_EQ(t["retried_attempts"], 0) << t.dump();
  EXPECT_EQ(t["received_by_learners"], t["published"]);
}

TEST(Scale, TenEvaluationRequestsInARowToTheSameServicesGiveTheSameAnswer) {
  const int domain = 223;
  services::LocalServices local;
  local.simulators = 2;
  local.slots = 2;
  local.learner = false;
  auto children = services::StartLocalServices(local, domain, FreshDir("soak-logs"), "warn");
  transport::Participant participant({domain, "soak-test"});
  services::PeerDirectory peers(participant);
  services::WaitForServices(peers, {"simulator", "perception", "evaluator"}, 60.0);
  nlohmann::json first;
  for (int i = 0; i < 10; ++i) {
    // 10 s is far beyond the 4 episodes' work (about 0.3 s here) but short of the evaluator's
    // 15 s lease: a request with a stalled episode fails.
    nlohmann::json answer = services::RequestEvaluation(
        participant, "soak-test", "tpm", "head/swing", "episode_s: 4.0", 4, 1, 7, 10.0);
    answer.erase("trace");
    EXPECT_EQ(answer["failed_episodes"], 0) << "request " << i;
    if (i == 0) {
      first = answer;
    } else {
      EXPECT_EQ(answer, first) << "request " << i;
    }
  }
  for (auto& c : children) c.Stop();
}

// A simulator's slots in two lanes, each lane's slots stepped on two threads, and perception
// tracking the frames of two envs at once give the same episodes as one lane and one thread each:
// the worlds and the extractors are independent, and the rows keep their order (domain 217).
TEST(Scale, LanesAndSteppingAndTrackingOnTwoThreadsGiveTheSameEpisodes) {
  const int domain = 217;
  nlohmann::json answers[2];
  for (int threads = 1; threads <= 2; ++threads) {
    services::LocalServices local;
    local.simulators = 1;
    local.slots = 4;
    local.lanes = threads;
    local.stepping_threads = threads;
    local.extracting_threads = threads;
    local.learner = false;
    auto children = services::StartLocalServices(
        local, domain, FreshDir("threads-" + std::to_string(threads) + "-logs"), "warn");
    transport::Participant participant({domain, "threads-test"});
    services::PeerDirectory peers(participant);
    services::WaitForServices(peers, {"simulator", "perception", "evaluator"}, 60.0);
    answers[threads - 1] = services::RequestEvaluation(
        participant, "threads-test", "tpm", "head/swing", "episode_s: 3.0", 8, 1, 11, 20.0);
    answers[threads - 1].erase("trace");
    EXPECT_EQ(answers[threads - 1]["failed_episodes"], 0) << "threads " << threads;
    // The 8 episodes of one length end four at a time. A reset slot's first row is held only for
    // a step of slots that await actions: before 2026-12-24 a slot counted as awaiting its own
    // queued row, so all 8 first rows waited out kResetHoldS (20 ms) each time.
    std::this_thread::sleep_for(std::chrono::milliseconds(600));  // a heartbeat with the counters
    for (const auto& s : peers.Live("simulator")) {
      EXPECT_LT(services::CounterValue(s, "held_rows", 99), 4) << "threads " << threads;
    }
    for (auto& c : children) c.Stop();
  }
  EXPECT_EQ(answers[1], answers[0]);
}

// The short version of tests/bench/load_soak_bench.cpp: head episodes without a break on 2 x 2
// envs, a CPU hog (a busy process per core) beside them for 3 s, then quiet again. The run must
// come back (a livelocked reader, as issue 14 found in Fast DDS's GAP processing, would not) and
// no service may be left spending more per step than before. The bounds are loose on purpose:
// other tests share the cores (domain 198).
TEST(Scale, ARunComesBackFromABurstOfCpuLoadWithNoServiceLeftBusier) {
  const int domain = 198;
  services::LocalServices local;
  local.simulators = 2;
  local.slots = 2;
  local.evaluator = false;
  const std::string logs = FreshDir("burst-logs");
  auto children = services::StartLocalServices(local, domain, logs, "warn");
  transport::Participant participant({domain, "burst-test"});
  services::PeerDirectory peers(participant);
  services::WaitForServices(peers, {"simulator", "perception", "learner"}, 60.0);
  services::EpisodeRunner runner(participant, peers,
                                 services::RunnerOptions{services::topics::kLearnerActor, 15.0});
  constexpr int kSeconds = 14, kHogFrom = 5, kHogTo = 8;
  std::vector<coord::EpisodeSpec> specs;  // more than 14 s can run: the run ends by time
  for (uint64_t i = 0; i < 2000; ++i) {
    specs.push_back({i, core::EpisodeSeed(5, i), "head/swing", "", "tpm"});
  }
  std::atomic<long> steps{0};
  const double start = core::MonotonicSeconds();
  services::RunHooks hooks;
  hooks.on_transitions = [&](std::vector<coord::Transition>&& t) {
    steps += static_cast<long>(t.size());
  };
  hooks.enough = [&] { return core::MonotonicSeconds() - start > kSeconds; };
  const std::atomic<bool> stop{false};
  std::thread run([&] { runner.Run(specs, [](coord::CompletedEpisode&&) {}, stop, hooks); });
  const auto cpu = [&] {
    std::vector<double> c;
    for (const auto& p : children) c.push_back(bench::CpuSeconds(p.Pid()));
    return c;
  };
  std::vector<double> rate;
  std::vector<double> cpu_before_from, cpu_before_to, cpu_after_from;
  long steps_before_from = 0, steps_before_to = 0, steps_after_from = 0;
  std::vector<services::ChildProcess> hog;
  long last = 0;
  for (int second = 1; second <= kSeconds; ++second) {
    std::this_thread::sleep_until(std::chrono::steady_clock::now() +
                                  std::chrono::duration<double>(start + second -
                                                                core::MonotonicSeconds()));
    const long now = steps.load();
    rate.push_back(static_cast<double>(now - last));
    last = now;
    if (second == 1) { cpu_before_from = cpu(); steps_before_from = now; }
    if (second == kHogFrom) {
      cpu_before_to = cpu();
      steps_before_to = now;
      for (unsigned i = 0; i < std::max(1U, std::thread::hardware_concurrency()); ++i) {
        hog.emplace_back(std::vector<std::string>{"/bin/sh", "-c", "while :; do :; done"},
                         logs + "/hog.log");
      }
    }
    if (second == kHogTo) {
      for (auto& h : hog) h.Stop(5.0);
      hog.clear();
      cpu_after_from = cpu();
      steps_after_from = now;
    }
  }
  const std::vector<double> cpu_after_to = cpu();
  const long steps_after_to = steps.load();
  run.join();
  for (auto& c : children) c.Stop();
  std::vector<double> unloaded(rate.begin() + 1, rate.begin() + kHogFrom - 1);
  std::sort(unloaded.begin(), unloaded.end());
  const double unloaded_rate = unloaded[unloaded.size() / 2];
  const double best_after = *std::max_element(rate.begin() + kHogTo + 1, rate.end());
  std::printf("unloaded %.0f steps/s, best second after the hog %.0f\n", unloaded_rate,
              best_after);
  ASSERT_GT(unloaded_rate, 0.0);
  EXPECT_GT(best_after, 0.5 * unloaded_rate);
  for (size_t i = 0; i < children.size(); ++i) {
    const double before = (cpu_before_to[i] - cpu_before_from[i]) /
                          static_cast<double>(std::max(1L, steps_before_to - steps_before_from));
    const double after = (cpu_after_to[i] - cpu_after_from[i]) /
                         static_cast<double>(std::max(1L, steps_after_to - steps_after_from));
    std::printf("service %zu: %.1f -> %.1f us per step\n", i, before * 1e6, after * 1e6);
    // One clock tick (10 ms) over a few thousand steps is a few us: allowed beside the factor.
    EXPECT_LT(after, 2.0 * before + 10e-6) << "service " << i;
  }
}

}  // namespace
}  // namespace pursuit::testing
