// What the mobile robot's vision costs per frame (seed 001's card managed about 200 8x8 SAD
// correlations per frame at 30 Hz): rendering the 112 x 80 colour frame, the 5 x 7 carpet grid
// with its processing, and SAD tracking of a target, over the frames of hard-wired servo episodes;
// and what the tracker holds: on mobile/forage (hard-wired forage), how many tracked frames are on
// one of the layout's small objects rather than a pillar, the pot or a wall's end.
//   pursuit_mobile_perception_bench [--episodes N] [--scenario mobile/forage]
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "pursuit/robots/mobile/mobile_controllers.hpp"
#include "pursuit/robots/mobile/mobile_env.hpp"
#include "pursuit/robots/mobile/mobile_features.hpp"
#include "pursuit/robots/mobile/mobile_observation.hpp"
#include "pursuit/robots/mobile/mobile_scenario.hpp"

using namespace pursuit;

int main(int argc, char** argv) {
  CLI::App app("mobile robot perception cost per frame");
  int episodes = 20;
  std::string scenario = "mobile/servo";
  app.add_option("--episodes", episodes, "episodes of the hard-wired behaviour");
  app.add_option("--scenario", scenario, "mobile/servo (hard-wired servo) or mobile/forage "
                                         "(hard-wired forage)")
      ->check(CLI::IsMember({"mobile/servo", "mobile/forage"}));
  CLI11_PARSE(app, argc, argv);
  const auto config = robots::mobile::BuildMobileScenario(scenario, "", "bench");
  sim::MobileEnv env(config);
  perception::MobileFeatureExtractor features({});
  learn::MobileControllerConfig c;
  c.camera = config.camera;
  auto servo = scenario == "mobile/servo" ? learn::MakeHardwiredServo(c) : learn::MakeHardwired(c);
  // A tracked frame is on an object when the tracked position is within 8 px of the in-view
  // object nearest the goal position (the env's ground truth): a lower bound where several
  // objects are in view.
  const double near_x = 8.0 / (config.camera.width / 2.0), near_y = 8.0 / (config.camera.height / 2.0);
  long on_object = 0;
  double reached = 0;
  using Clock = std::chrono::steady_clock;
  double step_s = 0, perceive_s = 0;
  long frames = 0, tracked = 0, correlations = 0;
  for (int e = 1; e <= episodes; ++e) {
    env.Reset(static_cast<uint64_t>(e));
    features.Reset();
    sim::StepOutcome out;
    do {
      const auto t0 = Clock::now();
      const auto f = features.Process(env.Reading().image, env.Reading().proprioception);
      const auto t1 = Clock::now();
      perceive_s += std::chrono::duration<double>(t1 - t0).count();
      ++frames;
      correlations += f.correlations;
      tracked += f.tracking ? 1 : 0;
      const auto truth = env.GroundTruth();
      auto value = [&truth](const char* name) {
        for (const auto& [n, v] : truth) if (n == name) return v;
        return 0.0;
      };
      if (f.tracking && value("in_view") > 0.5 &&
          std::abs(f.values[learn::kMobileX] - value("target_x")) <= near_x &&
          std::abs(f.values[learn::kMobileY] - value("target_y")) <= near_y) {
        ++on_object;
      }
      learn::Matrix obs(1, learn::kMobileObservationSize);
      for (int i = 0; i < learn::kMobileObservationSize; ++i) obs(0, i) = f.values[i];
      const learn::Matrix a = servo->Act(obs);
      const double action[2] = {a(0, 0), a(0, 1)};
      const auto t2 = Clock::now();
      out = env.Step(action);  // physics, rendering, the env's own grid for the reward
      step_s += std::chrono::duration<double>(Clock::now() - t2).count();
    } while (!out.terminated && !out.truncated);
    for (const auto& [n, v] : env.GroundTruth()) reached += n == "reached" ? v : 0.0;
  }
  std::printf("%s: frames %ld (%ld tracking, %ld of them on an object)\n", scenario.c_str(),
              frames, tracked, on_object);
  if (scenario == "mobile/forage") std::printf("objects reached: %.0f\n", reached);
  std::printf("perception per frame: %.0f us (grid + tracking), %.0f SAD 8x8 correlations\n",
              1e6 * perceive_s / frames, static_cast<double>(correlations) / frames);
  std::printf("env step per frame:   %.0f us (10 ODE substeps, ray-cast render, reward grid)\n",
              1e6 * step_s / frames);
  return 0;
}
