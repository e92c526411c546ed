// pursuit-learner: hosts policies, answers observations with actions in batches, receives
// pooled experience.
#include "pursuit/services/learner_service.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/main_support.hpp"

int main(int argc, char** argv) {
  using namespace pursuit::services;
  CLI::App app{"pursuit-learner: hosts policies and answers observations with actions"};
  CommonFlags flags;
  AddCommonFlags(app, flags);
  LearnerOptions options;
  app.add_option("--behaviour", options.behaviours,
                 "policy to host (repeatable; default: the --experiment's training behaviour, or "
                 "every known policy without --experiment)");
  std::string experiment;
  app.add_option("--experiment", experiment,
                 "experiment YAML whose `learner` section configures the learning behaviour");
  std::vector<std::string> sets;
  app.add_option("--set", sets, "override a key of the experiment (repeatable)");
  CLI11_PARSE(app, argc, argv);
  options.service_id = flags.id;
  if (!experiment.empty()) {
    const int rc = GuardedMain("pursuit-learner", [&] {
      const Experiment e = LoadExperiment(experiment, sets);
      options.learning = e.learner;
      options.experiment_name = e.name;
      options.experiment_yaml = e.effective_yaml;
      options.trained_scenario = e.train.scenario;
      // An experiment's learner hosts the behaviour that acts in its training episodes (its
      // status then lists that learner's counters only), unless --behaviour says otherwise.
      if (options.behaviours.empty()) options.behaviours = {e.train.behaviour};
      return 0;
    });
    if (rc != 0) return rc;
  }
  return RunServiceMain("pursuit-learner", flags, [&](pursuit::transport::Participant& p) {
    return std::make_unique<LearnerService>(p, options);
  });
}
