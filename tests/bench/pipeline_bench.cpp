// Throughput of a scenario in-process versus through the five-service pipeline, the same
// baseline controller on the same episodes; and control-step latency (SensorBatch published ->
// ActionBatch received at the simulator) p50/p99.
//
//   build/bin/pursuit_pipeline_bench [--scenario head/swing] [--policy tpm] [--episodes 16]
//                                    [--simulators 2] [--slots 2] [--lanes 1]
//                                    [--stepping-threads 1] [--extracting-threads 1]
//   (the snake: --scenario snake/train --policy gait-steer)
//
// The pipeline runs the episodes twice: first on the services just started (start-up included,
// printed as "the first time"), then again on the same services, which is the figure compared
// with in-process; latency percentiles cover both.
//
// In-process: one thread steps envs round-robin: render, perceive, act, physics, through the
// robot's plug-in (the env, feature extractor and baseline the services use).
// Pipeline: pursuit-simulator x M (S slots each), pursuit-perception and pursuit-learner as
// separate processes on a private DDS domain, episodes scheduled by the coordinator's runner.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/core/seeding.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/child_process.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/episode_runner.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/services/topics.hpp"
#include "local_pipeline.hpp"
#include "process_cpu.hpp"

namespace {

using namespace pursuit;

struct InProcessResult {
  double steps_per_s = 0.0;
  long steps = 0;
};

InProcessResult InProcess(const std::string& scenario_name, const std::string& policy_name,
                          int episodes, int envs, uint64_t run_seed) {
  const robots::Robot* robot = robots::Robots().FindForScenario(scenario_name);
  if (robot == nullptr) throw std::invalid_argument("unknown scenario " + scenario_name);
  const auto scenario = robot->Build(scenario_name, "", "bench");
  auto policy = scenario->MakeBaseline(policy_name);
  struct Slot {
    std::unique_ptr<sim::Env> env;
    std::unique_ptr<robots::FeatureExtractor> features;
    bool active = false;
  };
  std::vector<Slot> slots(static_cast<size_t>(envs));
  for (auto& s : slots) {
    s.env = scenario->MakeEnv();
    s.features = robot->MakeFeatureExtractor({});
  }
  int next_episode = 0;
  InProcessResult result;
  const core::Stopwatch watch;
  const auto start_next = [&](Slot& s) {
    if (next_episode >= episodes) return;
    s.env->Reset(core::EpisodeSeed(run_seed, static_cast<uint64_t>(next_episode++)));
    s.features->Reset();
    s.active = true;
  };
  for (auto& s : slots) start_next(s);
  robots::Features f;
  std::string error;
  bool any = true;
  while (any) {
    any = false;
    for (auto& s : slots) {
      if (!s.active) continue;
      any = true;
      const auto& r = s.env->Reading();
      if (!s.features->Process(r.image, r.proprioception, f, error)) {
        throw std::runtime_error("perception: " + error);
      }
      learn::Matrix obs(1, static_cast<Eigen::Index>(f.values.size()));
      for (size_t k = 0; k < f.values.size(); ++k) obs(0, static_cast<Eigen::Index>(k)) = f.values[k];
      const learn::Matrix a = policy->Act(obs);
      std::vector<double> action(static_cast<size_t>(a.cols()));
      for (Eigen::Index k = 0; k < a.cols(); ++k) action[static_cast<size_t>(k)] = a(0, k);
      const auto out = s.env->Step(action);
      ++result.steps;
      if (out.truncated || out.terminated) {
        s.active = false;
        start_next(s);
      }
    }
  }
  result.steps_per_s = static_cast<double>(result.steps) / watch.Seconds();
  return result;
}

struct PipelineResult {
  double steps_per_s = 0.0;
  double cold_steps_per_s = 0.0;  // the same episodes run first, start-up included
  double cold_s = 0.0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double service_cpu_us_per_step = 0.0;  // user + system CPU of the service processes
};

PipelineResult Pipeline(const std::string& scenario, const std::string& policy, int episodes,
                        int simulators, int slots, int lanes, int stepping_threads,
                        int extracting_threads, uint64_t run_seed, int domain) {
  const std::string logs = std::filesystem::temp_directory_path() / "pursuit-bench-logs";
  services::LocalServices local;
  local.simulators = simulators;
  local.slots = slots;
  local.lanes = lanes;
  local.stepping_threads = stepping_threads;
  local.extracting_threads = extracting_threads;
  local.evaluator = false;
  bench::LocalPipeline pipeline(local, domain, logs, "bench",
                                {"simulator", "perception", "learner"});
  const auto& children = pipeline.children;
  services::EpisodeRunner runner(pipeline.participant, pipeline.peers,
                                 services::RunnerOptions{services::topics::kLearnerActor, 15.0});
  std::vector<coord::EpisodeSpec> specs;
  for (int i = 0; i < episodes; ++i) {
    specs.push_back({static_cast<uint64_t>(i), core::EpisodeSeed(run_seed, static_cast<uint64_t>(i)),
                     scenario, "", policy});
  }
  long steps = 0;
  const std::atomic<bool> stop{false};
  const auto count = [&](coord::CompletedEpisode&& e) {
    steps += static_cast<long>(e.transitions.size());
  };
  PipelineResult r;
  // First cold: the services have just started, and the first episodes wait for DDS to match
  // their readers and writers (the runner, up to 3 s; a simulator's first batch, 0.1 s or more).
  // That is a run's start-up, paid once; the same episodes again, on the warm services, give
  // the rate of a run in its stride, which is what the in-process loop measures.
  {
    const core::Stopwatch cold;
    runner.Run(specs, count, stop);
    r.cold_s = cold.Seconds();
    r.cold_steps_per_s = static_cast<double>(steps) / r.cold_s;
  }
  steps = 0;
  // The same seeds under new episode ids: a simulator refuses an attempt it has run before.
  for (auto& spec : specs) spec.episode_id += static_cast<uint64_t>(episodes);
  // (the runner counts every committed episode's transitions: the same episodes as in-process)
  const double cpu_before = bench::CpuSeconds(children);
  const core::Stopwatch watch;
  runner.Run(specs, count, stop);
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
  CLI::App app{"pursuit_pipeline_bench: steps/s in-process vs the five-service pipeline"};
  std::string scenario = "head/swing";
  std::string policy = "tpm";
  int episodes = 16;
  int simulators = 2;
  int slots = 2;
  int domain = 190;
  int lanes = 0;
  int stepping_threads = 0;
  int extracting_threads = 0;
  app.add_option("--scenario", scenario, "scenario (head/swing; snake/train, snake/eval, ...)");
  app.add_option("--policy", policy, "the scenario robot's baseline (tpm; gait-steer, ...)");
  app.add_option("--episodes", episodes, "episodes per measurement")->check(CLI::PositiveNumber);
  app.add_option("--simulators", simulators, "simulator processes in the pipeline")
      ->check(CLI::PositiveNumber);
  app.add_option("--slots", slots, "envs per simulator")->check(CLI::PositiveNumber);
  app.add_option("--lanes", lanes, "each simulator's --lanes (0: the simulator's default)")
      ->check(CLI::Range(0, 256));
  app.add_option("--stepping-threads", stepping_threads,
                 "each simulator's --stepping-threads (0: the simulator's default)")
      ->check(CLI::Range(0, 256));
  app.add_option("--extracting-threads", extracting_threads,
                 "perception's --extracting-threads (0: perception's default)")
      ->check(CLI::Range(0, 256));
  app.add_option("--domain", domain, "DDS domain for the pipeline")->check(CLI::Range(0, 232));
  CLI11_PARSE(app, argc, argv);
  pursuit::core::SetupLogging("warn");
  const int envs = simulators * slots;
  InProcessResult in_process;
  PipelineResult pipe;
  try {
    in_process = InProcess(scenario, policy, episodes, envs, 7);
    pipe = Pipeline(scenario, policy, episodes, simulators, slots, lanes, stepping_threads,
                    extracting_threads, 7, domain);
  } catch (const std::exception& e) {  // caught, so that the services it started are stopped
    std::fprintf(stderr, "pursuit_pipeline_bench: %s\n", e.what());
    return 1;
  }
  std::printf("%s, controller %s: %d episodes (%ld steps), %d simulator(s) x %d slot(s)\n",
              scenario.c_str(), policy.c_str(), episodes, in_process.steps, simulators, slots);
  std::printf("in-process (1 thread):  %8.0f steps/s\n", in_process.steps_per_s);
  std::printf("pipeline (5 services):  %8.0f steps/s  (%.2fx in-process)\n", pipe.steps_per_s,
              pipe.steps_per_s / in_process.steps_per_s);
  std::printf("  the first time, start-up included: %.0f steps/s (%.2fx) in %.2f s\n",
              pipe.cold_steps_per_s, pipe.cold_steps_per_s / in_process.steps_per_s, pipe.cold_s);
  std::printf("control-step latency:   p50 %.0f us, p99 %.0f us (SensorBatch -> ActionBatch)\n",
              pipe.p50_us, pipe.p99_us);
  // The in-process loop does the same useful work on one busy thread: what the services use
  // beyond it per step is the pipeline's overhead (DDS, serialising, waking threads).
  const double useful_us = 1e6 / in_process.steps_per_s;
  std::printf("CPU per step:           services %.0f us, in-process %.0f us, overhead %.0f us\n",
              pipe.service_cpu_us_per_step, useful_us, pipe.service_cpu_us_per_step - useful_us);
  return 0;
}
