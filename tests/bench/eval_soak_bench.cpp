// Evaluation soak: the same evaluation request sent N times in a row to the same services, each
// request's wall time printed. Every request runs the same episodes (same seed, frozen
// controller), so the work is identical and any slowdown is the services'. Before the batched hot
// path, the evaluator opened readers per request and a second request could crawl for minutes
// (GAP processing of a late joiner, issue 14).
//
//   build/bin/pursuit_eval_soak_bench [--requests 50] [--scenario head/swing] [--policy tpm]
//                                     [--episodes 8] [--simulators 2] [--slots 2]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <vector>

#include "local_pipeline.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/services/child_process.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/status_board.hpp"

namespace {

using namespace pursuit;

struct SoakOptions {
  int requests = 50;
  std::string scenario = "head/swing";
  std::string policy = "tpm";
  int episodes = 8;
  int simulators = 2;
  int slots = 2;
  int domain = 191;
};

std::vector<double> RequestSeconds(const SoakOptions& o) {
  const std::string logs = std::filesystem::temp_directory_path() / "pursuit-soak-logs";
  services::LocalServices local;
  local.simulators = o.simulators;
  local.slots = o.slots;
  local.learner = false;
  bench::LocalPipeline pipeline(local, o.domain, logs, "soak-bench",
                                {"simulator", "perception", "evaluator"});
  std::vector<double> seconds;
  for (int i = 0; i < o.requests; ++i) {
    const core::Stopwatch watch;
    services::RequestEvaluation(pipeline.participant, "soak-bench", o.policy, o.scenario, "",
                                static_cast<uint32_t>(o.episodes), 1, 7, 600.0);
    seconds.push_back(watch.Seconds());
    std::printf("request %2d: %6.2f s\n", i + 1, seconds.back());
    std::fflush(stdout);
  }
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pursuit_eval_soak_bench: the same evaluation request N times in a row"};
  SoakOptions o;
  app.add_option("--requests", o.requests, "requests in a row");
  app.add_option("--scenario", o.scenario, "scenario evaluated");
  app.add_option("--policy", o.policy, "frozen controller (a hand-coded one needs no checkpoint)");
  app.add_option("--episodes", o.episodes, "episodes per request");
  app.add_option("--simulators", o.simulators, "simulator processes");
  app.add_option("--slots", o.slots, "envs per simulator");
  app.add_option("--domain", o.domain, "DDS domain");
  CLI11_PARSE(app, argc, argv);
  pursuit::core::SetupLogging("warn");
  std::vector<double> s;
  try {
    s = RequestSeconds(o);
  } catch (const std::exception& e) {  // caught, so that the services it started are stopped
    std::fprintf(stderr, "pursuit_eval_soak_bench: %s\n", e.what());
    return 1;
  }
  std::vector<double> sorted = s;
  std::sort(sorted.begin(), sorted.end());
  std::printf("%d requests of %d %s episodes (%s), %d simulator(s) x %d slot(s)\n", o.requests,
              o.episodes, o.scenario.c_str(), o.policy.c_str(), o.simulators, o.slots);
  std::printf("first %.2f s, median %.2f s, slowest %.2f s, last %.2f s (last/first %.2f)\n",
              s.front(), sorted[sorted.size() / 2], sorted.back(), s.back(),
              s.back() / s.front());
  return 0;
}
