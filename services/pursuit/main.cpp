// pursuit: the command line of Pursuit. See README.md, "Commands".
#include <CLI/CLI.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace pursuit;
  CLI::App app{
      "pursuit: robots learning visual target pursuit, distributed over DDS.\n"
      "Services (pursuit-simulator, -perception, -learner, -evaluator) are started locally on a\n"
      "private DDS domain unless --attach uses those already running on --domain."};
  app.require_subcommand(1);
  cli::TrainArgs train;
  cli::AddTrainOptions(*app.add_subcommand("train", "run an experiment and write a run directory"),
                       train);
  cli::EvalArgs eval;
  cli::AddEvalOptions(*app.add_subcommand("eval", "evaluate a policy on a scenario"), eval);
  cli::ProbeArgs probe;
  cli::AddProbeOptions(
      *app.add_subcommand("probe", "read a policy's implicit model out with synthetic states"),
      probe);
  cli::StatusArgs status;
  cli::AddStatusOptions(*app.add_subcommand("status", "list the live services on a DDS domain"),
                        status);
  CLI11_PARSE(app, argc, argv);
  if (app.got_subcommand("train")) return cli::RunTrain(train);
  if (app.got_subcommand("eval")) return cli::RunEval(eval);
  if (app.got_subcommand("probe")) return cli::RunProbe(probe);
  return cli::RunStatus(status);
}
