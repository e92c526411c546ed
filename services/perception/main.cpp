// pursuit-perception: SensorBatch -> ObservationBatch by template tracking (OpenCV).
#include "pursuit/services/main_support.hpp"
#include "pursuit/services/perception_service.hpp"

int main(int argc, char** argv) {
  using namespace pursuit::services;
  CLI::App app{"pursuit-perception: tracks the target in camera frames and publishes observations"};
  CommonFlags flags;
  AddCommonFlags(app, flags);
  PerceptionOptions options;
  app.add_option("--window", options.features.tracker.search_window,
                 "search window around the last target location, px")
      ->check(CLI::Range(8, 1024));
  app.add_option("--lost-score", options.features.tracker.lost_score,
                 "correlation below which the target counts as lost")
      ->check(CLI::Range(-1.0, 1.0));
  app.add_option("--simulators", options.simulators,
                 "serve only the simulators whose id matches this glob (e.g. "
                 "'simulator-hostA-*'; default: all)");
  app.add_option("--extracting-threads", options.extracting_threads,
                 "threads that track the frames of different envs at once (1: every frame on the "
                 "thread that received it)")
      ->check(CLI::Range(1, 256));
  CLI11_PARSE(app, argc, argv);
  options.service_id = flags.id;
  return RunServiceMain("pursuit-perception", flags, [&](pursuit::transport::Participant& p) {
    return std::make_unique<PerceptionService>(p, options);
  });
}
