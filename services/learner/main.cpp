// pursuit-learner: hosts policies, answers observations with actions in batches, receives
// pooled experience.
#include "pursuit/services/learner_service.hpp"
#include "pursuit/services/main_support.hpp"

int main(int argc, char** argv) {
  using namespace pursuit::services;
  CLI::App app{"pursuit-learner: hosts policies and answers observations with actions"};
  CommonFlags flags;
  AddCommonFlags(app, flags);
  LearnerOptions options;
  app.add_option("--behaviour", options.behaviours,
                 "policy to host (repeatable; default: every built-in policy)");
  CLI11_PARSE(app, argc, argv);
  options.service_id = flags.id;
  return RunServiceMain("pursuit-learner", flags, [&](pursuit::transport::Participant& p) {
    return std::make_unique<LearnerService>(p, options);
  });
}
