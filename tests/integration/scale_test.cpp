// Many envs, fast and steady (issue 14). More envs than Fast DDS's default resource limits allow
// (10 instances per topic): 16 envs on 4 simulator processes run a training run with no stalled
// episode and none run again (domain 216). Request after request: the same evaluation sent ten
// times in a row to the same services gets the same answer each time, none waiting out a lease
// (before the batched hot path, a second request could crawl for minutes; domain 223). The long
// version, with timings, is tests/bench/eval_soak_bench.cpp.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "pursuit/services/child_process.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/status_board.hpp"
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

}  // namespace
}  // namespace pursuit::testing
