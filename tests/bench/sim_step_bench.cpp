// Cost of the simulated worlds per frame and per control step (moved from the timing printouts
// of the unit tests HeadRender.TimingReport and SnakeEnv.CostPerControlStep):
//   BM_HeadRenderClean      HeadCamera::RenderClean, 160x120 board + one bullseye, no noise
//   BM_HeadRender           the same plus AddNoise (6 grey levels): one camera frame
//   BM_HeadEnvStep          HeadEnv::Step on head/swing (8 ODE steps + render), reset per episode
//   BM_SnakeEnvStep         SnakeEnv::Step on snake/train, indirect mode, b = 0, reset per episode
//   BM_SnakePhysicsStep     4 SnakeWorld::Substep calls: one 50 ms control step's ODE QuickSteps
//   BM_SnakeRender          SnakeCamera::Render, the 32x32 ray cast
// White-box: HeadCamera, SnakeWorld and SnakeCamera are private classes of libs/sim/src.
//
//   build/bin/pursuit_sim_bench [--benchmark_filter=Snake]

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <span>
#include <vector>

#include "head_camera.hpp"
#include "pursuit/robots/head/head_env.hpp"
#include "pursuit/robots/snake/snake_env.hpp"
#include "snake_camera.hpp"
#include "snake_world.hpp"

namespace {

using namespace pursuit::sim;

void BM_HeadRenderClean(benchmark::State& state) {
  const HeadScenarioConfig c = DefaultHeadScenario("head/swing");
  HeadCamera camera(c.camera, c.board, c.target_radius_m);
  const Vec3 target{0.1, 0.0, 0.64};
  int k = 0;
  for (auto _ : state) {
    cv::Mat image =
        camera.RenderClean(0.3 * std::sin(k++ * 0.01), std::span<const Vec3>(&target, 1));
    benchmark::DoNotOptimize(image.data);
  }
}
BENCHMARK(BM_HeadRenderClean)->Unit(benchmark::kMicrosecond);

void BM_HeadRender(benchmark::State& state) {
  const HeadScenarioConfig c = DefaultHeadScenario("head/swing");
  HeadCamera camera(c.camera, c.board, c.target_radius_m);
  cv::RNG rng(5);
  const Vec3 target{0.1, 0.0, 0.64};
  int k = 0;
  for (auto _ : state) {
    cv::Mat image =
        camera.RenderClean(0.3 * std::sin(k++ * 0.01), std::span<const Vec3>(&target, 1));
    camera.AddNoise(image, rng);
    benchmark::DoNotOptimize(image.data);
  }
}
BENCHMARK(BM_HeadRender)->Unit(benchmark::kMicrosecond);

void BM_HeadEnvStep(benchmark::State& state) {
  HeadEnv env(DefaultHeadScenario("head/swing"));
  uint64_t episode = 0;
  env.Reset(episode);
  int k = 0;
  for (auto _ : state) {
    const double a[1] = {0.5 * std::sin(k++ * 0.05)};
    const StepOutcome out = env.Step(a);
    if (out.terminated || out.truncated) {
      state.PauseTiming();
      env.Reset(++episode);
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HeadEnvStep)->Unit(benchmark::kMicrosecond);

void BM_SnakeEnvStep(benchmark::State& state) {
  SnakeEnv env(DefaultSnakeScenario("snake/train"));
  uint64_t episode = 0;
  env.Reset(episode);
  const double a[1] = {0.0};
  for (auto _ : state) {
    const StepOutcome out = env.Step(a);
    if (out.terminated || out.truncated) {
      state.PauseTiming();
      env.Reset(++episode);
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SnakeEnvStep)->Unit(benchmark::kMicrosecond);

void BM_SnakePhysicsStep(benchmark::State& state) {
  const SnakeRobotConfig robot;
  SnakeWorld world(robot);
  const std::vector<double> targets(robot.links - 1, 0.3);
  for (auto _ : state) {
    for (int s = 0; s < robot.physics_substeps; ++s) world.Substep(targets);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SnakePhysicsStep)->Unit(benchmark::kMicrosecond);

void BM_SnakeRender(benchmark::State& state) {
  SnakeWorld world(SnakeRobotConfig{});
  SnakeCamera camera(SnakeCameraConfig{}, 0.5);
  const std::array<double, 3> target{6.0, 0.0, 0.5};
  cv::Mat image;
  for (auto _ : state) {
    camera.Render(world.HeadPose(), target, image);
    benchmark::DoNotOptimize(image.data);
  }
}
BENCHMARK(BM_SnakeRender)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
