// What the mobile robot's vision costs per frame (seed 001's card managed about 200 8x8 SAD
// correlations per frame at 30 Hz): rendering the 112 x 80 colour frame, the 5 x 7 carpet grid
// with its processing, and SAD tracking of a target, over the frames of hard-wired servo episodes.
//   pursuit_mobile_perception_bench [--episodes N]
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>

#include "pursuit/robots/mobile/mobile_controllers.hpp"
#include "pursuit/robots/mobile/mobile_env.hpp"
#include "pursuit/robots/mobile/mobile_features.hpp"
#include "pursuit/robots/mobile/mobile_observation.hpp"
#include "pursuit/robots/mobile/mobile_scenario.hpp"

using namespace pursuit;

int main(int argc, char** argv) {
  CLI::App app("mobile robot perception cost per frame");
  int episodes = 20;
  app.add_option("--episodes", episodes, "hard-wired servo episodes on mobile/servo");
  CLI11_PARSE(app, argc, argv);
  const auto config = robots::mobile::BuildMobileScenario("mobile/servo", "", "bench");
  sim::MobileEnv env(config);
  perception::MobileFeatureExtractor features({});
  learn::MobileControllerConfig c;
  c.camera = config.camera;
  auto servo = learn::MakeHardwiredServo(c);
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
      learn::Matrix obs(1, learn::kMobileObservationSize);
      for (int i = 0; i < learn::kMobileObservationSize; ++i) obs(0, i) = f.values[i];
      const learn::Matrix a = servo->Act(obs);
      const double action[2] = {a(0, 0), a(0, 1)};
      const auto t2 = Clock::now();
      out = env.Step(action);  // physics, rendering, the env's own grid for the reward
      step_s += std::chrono::duration<double>(Clock::now() - t2).count();
    } while (!out.terminated && !out.truncated);
  }
  std::printf("frames %ld (%ld tracking)\n", frames, tracked);
  std::printf("perception per frame: %.0f us (grid + tracking), %.0f SAD 8x8 correlations\n",
              1e6 * perceive_s / frames, static_cast<double>(correlations) / frames);
  std::printf("env step per frame:   %.0f us (10 ODE substeps, ray-cast render, reward grid)\n",
              1e6 * step_s / frames);
  return 0;
}
