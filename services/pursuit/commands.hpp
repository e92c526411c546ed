#pragma once
// The `pursuit` CLI's subcommands. Each registers its options on a CLI11 subcommand and runs
// after parsing; `pursuit-coordinator` reuses the train command in attach mode.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "pursuit/services/main_support.hpp"

namespace pursuit::cli {

struct TrainArgs {
  std::string experiment;
  std::string resume;  // run directory to continue (instead of an experiment)
  std::string out;
  std::vector<std::string> sets;
  bool attach = false;
  bool restart_failed = false;
  bool domain_given = false;
  services::CommonFlags flags;
};
void AddTrainOptions(CLI::App& cmd, TrainArgs& args);
int RunTrain(TrainArgs& args);

struct EvalArgs {
  std::string policy;
  std::string scenario;
  int episodes = 20;
  int repeats = 1;
  uint64_t seed = 1;
  bool json = false;
  bool attach = false;
  bool domain_given = false;
  int simulators = 1;
  int slots = 4;
  std::string experiment;  // optional: scenario overrides come from its `scenarios` section
  std::vector<std::string> sets;
  std::string out;
  services::CommonFlags flags;
};
void AddEvalOptions(CLI::App& cmd, EvalArgs& args);
int RunEval(EvalArgs& args);

struct ProbeArgs {
  std::string policy;
  std::string probe;
  bool json = false;
  bool attach = false;
  bool domain_given = false;
  std::string experiment;  // optional: the swing scenario's overrides (pendulum, camera, rate)
  std::vector<std::string> sets;
  std::string out;
  services::CommonFlags flags;
};
void AddProbeOptions(CLI::App& cmd, ProbeArgs& args);
int RunProbe(ProbeArgs& args);

struct StatusArgs {
  bool json = false;
  double wait_s = 2.0;
  services::CommonFlags flags;
};
void AddStatusOptions(CLI::App& cmd, StatusArgs& args);
int RunStatus(const StatusArgs& args);

// A private domain for services this process starts itself: unlikely to meet another run's.
int PrivateDomain();

}  // namespace pursuit::cli
