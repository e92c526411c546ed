// Soak under load: head/swing episodes (TPM, acted on by the learner service) run without a break
// on M simulators x S slots for --seconds, while bursts of load come and go beside them: every
// --burst-every seconds, for --burst-s seconds, either a CPU hog (one busy process per core) or a
// second `pursuit train` run on another domain (started, then stopped with SIGINT). Steps/s is
// sampled every second. For each burst it prints the steps/s during it and how long after its
// end the rate was back to 90 % of the unloaded rate (the median of the seconds before the first
// burst); and each service's CPU share and CPU per step before the first burst and over the
// last burst-free interval, with each interval's rate, so that a service left busier shows.
//
//   build/bin/pursuit_load_soak_bench [--seconds 600] [--burst-every 60] [--burst-s 15]
//                                     [--simulators 2] [--slots 2]
#include <signal.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "local_pipeline.hpp"
#include "process_cpu.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/core/seeding.hpp"
#include "pursuit/services/child_process.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/episode_runner.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/services/topics.hpp"

namespace {

using namespace pursuit;

struct SoakOptions {
  double seconds = 600;
  double burst_every = 60;
  double burst_s = 15;
  int simulators = 2;
  int slots = 2;
  int domain = 193;
  std::string experiment = "deploy/experiments/head-tpm.yaml";  // the second run's
};

// One burst of load beside the soak: busy processes, or a second training run.
class Burst {
 public:
  Burst(int index, const SoakOptions& o, const std::string& logs) {
    if (index % 2 == 0) {
      kind_ = "cpu hog";
      const unsigned cores = std::max(1U, std::thread::hardware_concurrency());
      for (unsigned i = 0; i < cores; ++i) {
        load_.emplace_back(std::vector<std::string>{"/bin/sh", "-c", "while :; do :; done"},
                           logs + "/hog.log");
      }
    } else {
      kind_ = "second run";
      const std::string out = logs + "/second-run-" + std::to_string(index);
      std::filesystem::remove_all(out);
      load_.emplace_back(std::vector<std::string>{services::ExecutableDirectory() + "/pursuit",
                                                  "train", o.experiment, "--out", out, "--domain",
                                                  std::to_string(o.domain + 1), "--set",
                                                  "train.episodes=400", "--log-level", "warn"},
                         out + ".log");
    }
  }
  ~Burst() {
    for (auto& p : load_) {
      p.Signal(SIGINT);  // a run stops as a user would stop it; the hog ends on it too
      p.Stop(5.0);
    }
  }
  const std::string& Kind() const { return kind_; }

 private:
  std::string kind_;
  std::vector<services::ChildProcess> load_;
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct ServiceCpu {
  std::vector<double> at;  // CPU seconds per child at one instant
  double when = 0.0;
  long steps = 0;  // the soak's steps by then: a share is compared per step, at any rate
};

ServiceCpu Sample(const std::vector<services::ChildProcess>& children, long steps) {
  ServiceCpu s;
  s.when = core::MonotonicSeconds();
  s.steps = steps;
  for (const auto& c : children) s.at.push_back(bench::CpuSeconds(c.Pid()));
  return s;
}

// What the soak saw: steps in each second, the burst each second fell in (-1: none), and the
// services' CPU over the unloaded start and over the quiet end.
struct SoakRecord {
  std::vector<double> rate;
  std::vector<int> burst_of;
  std::vector<std::string> burst_kinds;
  ServiceCpu unloaded_from, unloaded_to, quiet_from, quiet_to;
};

// Samples steps/s every second for the soak's length, starting and ending the bursts.
SoakRecord Watch(const SoakOptions& o, const std::atomic<long>& steps, double start,
                 const std::vector<services::ChildProcess>& children, const std::string& logs) {
  SoakRecord r;
  std::unique_ptr<Burst> burst;
  long last = 0;
  r.unloaded_from = Sample(children, steps.load());
  r.unloaded_to = r.unloaded_from;
  for (int second = 1; second <= static_cast<int>(o.seconds); ++second) {
    const double t = static_cast<double>(second);
    std::this_thread::sleep_until(std::chrono::steady_clock::time_point(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(start + t))));
    const long now = steps.load();
    r.rate.push_back(static_cast<double>(now - last));
    last = now;
    const int bursts = static_cast<int>(r.burst_kinds.size());
    r.burst_of.push_back(burst ? bursts - 1 : -1);
    const double in_period = std::fmod(t, o.burst_every);
    if (!burst && t >= o.burst_every && in_period < 1.0 && t + o.burst_s < o.seconds) {
      if (bursts == 0) r.unloaded_to = Sample(children, now);
      burst = std::make_unique<Burst>(bursts, o, logs);
      r.burst_kinds.push_back(burst->Kind());
      std::printf("%4d s: burst %d (%s) starts\n", second, bursts + 1, burst->Kind().c_str());
    } else if (burst && in_period >= o.burst_s) {
      burst.reset();
      r.quiet_from = Sample(children, now);
      std::printf("%4d s: burst %d ends\n", second, bursts);
    }
    std::fflush(stdout);
  }
  r.quiet_to = Sample(children, steps.load());
  return r;
}

void Report(const SoakOptions& o, const SoakRecord& r,
            const std::vector<services::ServiceCommand>& commands) {
  // The unloaded rate: the seconds before the first burst, the first 5 (start-up) left out.
  const size_t first_burst = static_cast<size_t>(std::min(o.burst_every, o.seconds));
  const double unloaded =
      Median(std::vector<double>(r.rate.begin() + std::min<size_t>(5, first_burst),
                                 r.rate.begin() + static_cast<long>(first_burst) - 1));
  std::printf("\nunloaded: %.0f steps/s (median over seconds 5-%zu)\n", unloaded, first_burst);
  for (size_t b = 0; b < r.burst_kinds.size(); ++b) {
    std::vector<double> during;
    size_t end = 0;
    for (size_t i = 0; i < r.burst_of.size(); ++i) {
      if (r.burst_of[i] == static_cast<int>(b)) {
        during.push_back(r.rate[i]);
        end = i + 1;
      }
    }
    size_t back = end;
    while (back < r.rate.size() && r.rate[back] < 0.9 * unloaded) ++back;
    const std::string when = back < r.rate.size() ? std::to_string(back - end) + " s after its end"
                                                  : "never within the soak";
    std::printf("burst %zu (%s): %.0f steps/s during it; back to 90 %% %s\n", b + 1,
                r.burst_kinds[b].c_str(), Median(during), when.c_str());
  }
  const auto share = [](const ServiceCpu& from, const ServiceCpu& to, size_t i) {
    return 100.0 * (to.at[i] - from.at[i]) / std::max(1e-9, to.when - from.when);
  };
  // CPU per step as well as the share: a service left busier spends more per step, while a
  // quiet end that runs faster than the start raises every share alike.
  const auto per_step = [](const ServiceCpu& from, const ServiceCpu& to, size_t i) {
    return 1e6 * (to.at[i] - from.at[i]) / static_cast<double>(std::max(1L, to.steps - from.steps));
  };
  const auto rate = [](const ServiceCpu& from, const ServiceCpu& to) {
    return static_cast<double>(to.steps - from.steps) / std::max(1e-9, to.when - from.when);
  };
  std::printf("\nservice CPU, before the first burst (%.0f steps/s) -> after the last one "
              "(%.0f steps/s):\n",
              rate(r.unloaded_from, r.unloaded_to), rate(r.quiet_from, r.quiet_to));
  for (size_t i = 0; i < commands.size(); ++i) {
    std::printf("  %-12s %5.1f %% -> %5.1f %% of a core, %5.1f -> %5.1f us per step\n",
                commands[i].name.c_str(), share(r.unloaded_from, r.unloaded_to, i),
                share(r.quiet_from, r.quiet_to, i), per_step(r.unloaded_from, r.unloaded_to, i),
                per_step(r.quiet_from, r.quiet_to, i));
  }
}

int Soak(const SoakOptions& o) {
  const std::string logs = std::filesystem::temp_directory_path() / "pursuit-load-soak";
  std::filesystem::create_directories(logs);
  services::LocalServices local;
  local.simulators = o.simulators;
  local.slots = o.slots;
  local.evaluator = false;
  bench::LocalPipeline pipeline(local, o.domain, logs, "load-soak-bench",
                                {"simulator", "perception", "learner"});
  services::EpisodeRunner runner(pipeline.participant, pipeline.peers,
                                 services::RunnerOptions{services::topics::kLearnerActor, 15.0});
  // More episodes than the soak can run; it ends by time. (Sized for 6,000 steps/s, the soak of
  // 2026-12-24 ran out of episodes during its last burst once the pipeline ran 7,100: room for
  // 20,000 now.)
  std::vector<coord::EpisodeSpec> specs;
  const int episodes = static_cast<int>(o.seconds * 20000.0 / 180.0) + 16;
  for (int i = 0; i < episodes; ++i) {
    specs.push_back({static_cast<uint64_t>(i), core::EpisodeSeed(7, static_cast<uint64_t>(i)),
                     "head/swing", "", "tpm"});
  }
  std::atomic<long> steps{0};
  const double start = core::MonotonicSeconds();
  services::RunHooks hooks;
  hooks.on_transitions = [&](std::vector<coord::Transition>&& t) {
    steps += static_cast<long>(t.size());
  };
  hooks.enough = [&] { return core::MonotonicSeconds() - start > o.seconds; };
  const std::atomic<bool> stop{false};
  std::thread soak([&] {
    runner.Run(
        specs, [](coord::CompletedEpisode&&) {}, stop, hooks);
  });
  const SoakRecord record = Watch(o, steps, start, pipeline.children, logs);
  soak.join();
  Report(o, record, services::LocalServiceCommands(local, o.domain, logs, "warn"));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pursuit_load_soak_bench: steps/s of a long run with bursts of load beside it"};
  SoakOptions o;
  app.add_option("--seconds", o.seconds, "length of the soak");
  app.add_option("--burst-every", o.burst_every, "seconds from one burst's start to the next");
  app.add_option("--burst-s", o.burst_s, "length of a burst");
  app.add_option("--simulators", o.simulators, "simulator processes");
  app.add_option("--slots", o.slots, "envs per simulator");
  app.add_option("--domain", o.domain, "DDS domain (the second run uses the next one)");
  app.add_option("--experiment", o.experiment, "experiment of the second run");
  CLI11_PARSE(app, argc, argv);
  if (o.burst_s >= o.burst_every || o.seconds < 2 * o.burst_every) {
    std::fprintf(stderr,
                 "pursuit_load_soak_bench: need --burst-s < --burst-every and "
                 "--seconds >= 2 x --burst-every\n");
    return 2;
  }
  pursuit::core::SetupLogging("warn");
  try {
    return Soak(o);
  } catch (const std::exception& e) {  // caught, so that the services it started are stopped
    std::fprintf(stderr, "pursuit_load_soak_bench: %s\n", e.what());
    return 1;
  }
}
