// The snake's hand-coded baseline "gait-steer" (learn::GaitSteerController) on seed 002's tracks,
// in-process: SnakeEnv (indirect control) -> perception::SnakeObservation -> policy -> Step.
// Prints the success rate (StepOutcome.success at the episode's end), mean episode length, the
// share of steps with the target out of sight, the mean final head-to-target distance, and
// control steps per second of the whole loop (physics, rendering, features, policy).
//
//   build/bin/pursuit_snake_baseline_bench [--episodes 20] [--scenario snake/train]
//       [--gain 0.25] [--seed 0] [--lost search|straight]
//
// Episode i is reset with core::EpisodeSeed(seed, i).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/seeding.hpp"
#include "pursuit/robots/snake/snake_controllers.hpp"
#include "pursuit/robots/snake/snake_features.hpp"
#include "pursuit/robots/snake/snake_env.hpp"

namespace {

using namespace pursuit;

double Truth(const sim::Env& env, const std::string& name) {
  for (const auto& [key, value] : env.GroundTruth()) {
    if (key == name) return value;
  }
  return 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gait-steer baseline on the snake tracks (in-process)"};
  int episodes = 20;
  std::string scenario = "snake/train";
  learn::SnakeControllerConfig controller;
  uint64_t seed = 0;
  std::string lost = "search";
  app.add_option("--episodes", episodes, "episodes to run")->check(CLI::PositiveNumber);
  app.add_option("--scenario", scenario, "snake/train or snake/eval");
  app.add_option("--gain", controller.steer_gain,
                 "steer gain: desired path curvature per radian of bearing, 1/(m rad)");
  app.add_option("--seed", seed, "run seed; episode i uses core::EpisodeSeed(seed, i)");
  app.add_option("--lost", lost, "target out of sight: search (turn on) or straight")
      ->check(CLI::IsMember({"search", "straight"}));
  CLI11_PARSE(app, argc, argv);
  controller.search_when_lost = lost == "search";

  try {
    const auto config = sim::DefaultSnakeScenario(scenario, sim::SnakeControlMode::kIndirect);
    controller.hfov_deg = config.camera.hfov_deg;
    controller.image_width = config.camera.width;
    controller.module_length_m = config.gait.module_length_m;
    controller.bias_min_radius_m = config.gait.bias_min_radius_m;
    controller.max_bias = config.gait.max_bias;
    learn::GaitSteerController policy(controller);
    sim::SnakeEnv env(config);

    int successes = 0;
    long steps = 0;
    long unseen = 0;
    double final_distance = 0.0;
    learn::Matrix obs(1, policy.ObservationSize());
    const core::Stopwatch watch;
    for (int i = 0; i < episodes; ++i) {
      env.Reset(core::EpisodeSeed(seed, static_cast<uint64_t>(i)));
      sim::StepOutcome out;
      do {
        const auto& r = env.Reading();
        const std::vector<float> features = perception::SnakeObservation(r.image, r.proprioception);
        bool visible = false;
        learn::SnakeBearingFromRow(features.data(), controller.image_width, controller.hfov_deg,
                                   &visible);
        if (!visible) ++unseen;
        for (int k = 0; k < obs.cols(); ++k) obs(0, k) = features[static_cast<size_t>(k)];
        const double action = policy.Act(obs)(0, 0);
        out = env.Step(std::vector<double>{action});
        ++steps;
      } while (!out.terminated && !out.truncated);
      if (out.success) ++successes;
      final_distance += Truth(env, "distance_m");
    }
    const double seconds = watch.Seconds();
    std::printf("scenario %s  gain %.3g  lost %s  seed %llu  episodes %d\n", scenario.c_str(),
                controller.steer_gain, lost.c_str(), static_cast<unsigned long long>(seed),
                episodes);
    std::printf("success rate       %.1f %% (%d/%d)\n", 100.0 * successes / episodes, successes,
                episodes);
    std::printf("mean episode steps %.1f\n", static_cast<double>(steps) / episodes);
    std::printf("target unseen      %.1f %% of steps\n", 100.0 * unseen / steps);
    std::printf("mean final dist    %.2f m\n", final_distance / episodes);
    std::printf("steps/s            %.0f (%.1f us/step, %ld steps in %.1f s)\n", steps / seconds,
                1e6 * seconds / steps, steps, seconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
