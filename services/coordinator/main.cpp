// pursuit-coordinator: runs an experiment on the services already on the DDS domain (the
// multi-host form of `pursuit train --attach`).
#include "../pursuit/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pursuit-coordinator: runs an experiment on the services found on the DDS domain"};
  pursuit::cli::TrainArgs args;
  pursuit::cli::AddTrainOptions(app, args);
  CLI11_PARSE(app, argc, argv);
  args.attach = true;
  return pursuit::cli::RunTrain(args);
}
