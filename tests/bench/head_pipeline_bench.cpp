// Head-env throughput in-process versus through the five-service pipeline, same controller,
// same episodes; and control-step latency (SensorBatch published -> ActionBatch received at the
// simulator) p50/p99.
//
//   build/bin/pursuit_head_pipeline_bench [--episodes 16] [--simulators 2] [--slots 2]
//
// In-process: one thread steps envs round-robin: render, track, act (TPM), physics.
// Pipeline: pursuit-simulator x M (S slots each), pursuit-perception and pursuit-learner as
// separate processes on a private DDS domain, episodes scheduled by the coordinator's runner.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <thread>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/core/seeding.hpp"
#include "pursuit/robots/head/head_robot.hpp"
#include "pursuit/robots/head/head_features.hpp"
#include "pursuit/robots/head/head_scenario.hpp"
#include "pursuit/services/child_process.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/episode_runner.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/services/topics.hpp"
#include "pursuit/robots/head/head_env.hpp"
#include "local_pipeline.hpp"
#include "process_cpu.hpp"

namespace {

using namespace pursuit;

constexpr const char* kScenario = "head/swing";

double InProcessStepsPerSecond(int episodes, int envs, uint64_t run_seed) {
  const auto config = robots::head::BuildHeadScenario(kScenario, "", "bench");
  auto policy = robots::head::MakeHeadBaseline("tpm", config);
  struct Slot {
    std::unique_ptr<sim::HeadEnv> env;
    perception::HeadFeatureExtractor features{perception::HeadFeatureConfig{}};
    bool active = false;
  };
  std::vector<Slot> slots(static_cast<size_t>(envs));
  for (auto& s : slots) s.env = std::make_unique<sim::HeadEnv>(config);
  int next_episode = 0;
  long steps = 0;
  const core::Stopwatch watch;
  const auto start_next = [&](Slot& s) {
    if (next_episode >= episodes) return;
    s.env->Reset(core::EpisodeSeed(run_seed, static_cast<uint64_t>(next_episode++)));
    s.features.Reset();
    s.active = true;
  };
  for (auto& s : slots) start_next(s);
  bool any = true;
  while (any) {
    any = false;
    for (auto& s : slots) {
      if (!s.active) continue;
      any = true;
      const auto& r = s.env->Reading();
      const auto f = s.features.Process(r.image);
      learn::Matrix obs(1, learn::kHeadObservationSize);
      obs << r.proprioception[0], r.proprioception[1], f.x_px, f.dx_pxps, f.visible ? 1.0 : 0.0;
      const double a = policy->Act(obs)(0, 0);
      const auto out = s.env->Step(std::vector<double>{a});
      ++steps;
      if (out.truncated || out.terminated) {
        s.active = false;
        start_next(s);
      }
    }
  }
  return static_cast<double>(steps) / watch.Seconds();
}

struct PipelineResult {
  double steps_per_s = 0.0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double service_cpu_us_per_step = 0.0;  // user + system CPU of the service processes
};

PipelineResult Pipeline(int episodes, int simulators, int slots, uint64_t run_seed, int domain) {
  const std::string logs = std::filesystem::temp_directory_path() / "pursuit-bench-logs";
  services::LocalServices local;
  local.simulators = simulators;
  local.slots = slots;
  local.evaluator = false;
  bench::LocalPipeline pipeline(local, domain, logs, "bench",
                                {"simulator", "perception", "learner"});
  const auto& children = pipeline.children;
  services::EpisodeRunner runner(pipeline.participant, pipeline.peers,
                                 services::RunnerOptions{services::topics::kLearnerActor, 15.0});
  std::vector<coord::EpisodeSpec> specs;
  for (int i = 0; i < episodes; ++i) {
    specs.push_back({static_cast<uint64_t>(i), core::EpisodeSeed(run_seed, static_cast<uint64_t>(i)),
                     kScenario, "", "tpm"});
  }
  long steps = 0;
  const std::atomic<bool> stop{false};
  const double cpu_before = bench::CpuSeconds(children);
  const core::Stopwatch watch;
  runner.Run(specs, [&](coord::CompletedEpisode&& e) { steps += static_cast<long>(e.transitions.size()); },
             stop);
  PipelineResult r;
  r.steps_per_s = static_cast<double>(steps) / watch.Seconds();
  r.service_cpu_us_per_step =
      (bench::CpuSeconds(children) - cpu_before) * 1e6 / static_cast<double>(std::max(1L, steps));
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // one more heartbeat
  double n = 0;
  for (const auto& s : pipeline.peers.Live("simulator")) {
    r.p50_us += services::CounterValue(s, "latency_p50_us", 0);
    r.p99_us = std::max(r.p99_us, services::CounterValue(s, "latency_p99_us", 0));
    n += 1;
  }
  if (n > 0) r.p50_us /= n;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pursuit_head_pipeline_bench: head-env steps/s in-process vs five-service pipeline"};
  int episodes = 16;
  int simulators = 2;
  int slots = 2;
  int domain = 190;
  app.add_option("--episodes", episodes, "episodes per measurement (180 steps each)");
  app.add_option("--simulators", simulators, "simulator processes in the pipeline");
  app.add_option("--slots", slots, "envs per simulator");
  app.add_option("--domain", domain, "DDS domain for the pipeline");
  CLI11_PARSE(app, argc, argv);
  pursuit::core::SetupLogging("warn");
  const int envs = simulators * slots;
  const double in_process = InProcessStepsPerSecond(episodes, envs, 7);
  PipelineResult pipe;
  try {
    pipe = Pipeline(episodes, simulators, slots, 7, domain);
  } catch (const std::exception& e) {  // caught, so that the services it started are stopped
    std::fprintf(stderr, "pursuit_head_pipeline_bench: %s\n", e.what());
    return 1;
  }
  std::printf("episodes %d x 180 steps, %d simulator(s) x %d slot(s), controller tpm\n", episodes,
              simulators, slots);
  std::printf("in-process (1 thread):  %8.0f steps/s\n", in_process);
  std::printf("pipeline (5 services):  %8.0f steps/s  (%.2fx in-process)\n", pipe.steps_per_s,
              pipe.steps_per_s / in_process);
  std::printf("control-step latency:   p50 %.0f us, p99 %.0f us (SensorBatch -> ActionBatch)\n",
              pipe.p50_us, pipe.p99_us);
  // The in-process loop does the same useful work on one busy thread: what the services use
  // beyond it per step is the pipeline's overhead (DDS, serialising, waking threads).
  const double useful_us = 1e6 / in_process;
  std::printf("CPU per step:           services %.0f us, in-process %.0f us, overhead %.0f us\n",
              pipe.service_cpu_us_per_step, useful_us, pipe.service_cpu_us_per_step - useful_us);
  return 0;
}
