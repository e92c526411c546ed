// pursuit-simulator: ODE worlds, `--slots` envs at once: one SensorBatch per step for ActionBatches.
#include "pursuit/services/main_support.hpp"
#include "pursuit/services/simulator_service.hpp"

int main(int argc, char** argv) {
  using namespace pursuit::services;
  CLI::App app{"pursuit-simulator: runs robot worlds (ODE) for the episodes a coordinator sends"};
  CommonFlags flags;
  AddCommonFlags(app, flags);
  int slots = 2;
  app.add_option("--slots", slots, "environments run in parallel")->check(CLI::Range(1, 256));
  int stepping_threads = 1;
  app.add_option("--stepping-threads", stepping_threads,
                 "threads that step the slots of one action batch at once, at most one per slot "
                 "(1: every slot on the thread that received the actions)")
      ->check(CLI::Range(1, 256));
  int lanes = 1;
  app.add_option("--lanes", lanes,
                 "lanes the slots are dealt into, each stepped and published on its own, so that "
                 "one steps while another's actions are on their way (1: one batch of all slots "
                 "per step; at most one lane per slot)")
      ->check(CLI::Range(1, 256));
  CLI11_PARSE(app, argc, argv);
  return RunServiceMain("pursuit-simulator", flags, [&](pursuit::transport::Participant& p) {
    return std::make_unique<SimulatorService>(p, SimulatorOptions{flags.id, slots, stepping_threads, lanes});
  });
}
