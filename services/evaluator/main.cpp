// pursuit-evaluator: answers evaluation requests with the seed's metrics.
#include "pursuit/services/evaluator_service.hpp"
#include "pursuit/services/main_support.hpp"

int main(int argc, char** argv) {
  using namespace pursuit::services;
  CLI::App app{"pursuit-evaluator: runs evaluation episodes with frozen policies on request"};
  CommonFlags flags;
  AddCommonFlags(app, flags);
  EvaluatorOptions options;
  app.add_option("--lease", options.lease_s, "seconds without a sample before an episode is re-run")
      ->check(CLI::Range(0.5, 3600.0));
  CLI11_PARSE(app, argc, argv);
  options.service_id = flags.id;
  return RunServiceMain("pursuit-evaluator", flags, [&](pursuit::transport::Participant& p) {
    return std::make_unique<EvaluatorService>(p, options);
  });
}
