// The head pipeline without DDS: the simulator's rendered frames go through perception's tracker
// and a hand-coded controller in one process. Checks that the parts agree with each other
// (perception finds what the simulator drew) and that TPM keeps a swinging target in view.
#include <gtest/gtest.h>

#include <cmath>

#include "pursuit/robots/head/head_controllers.hpp"
#include "pursuit/robots/head/head_features.hpp"
#include "pursuit/robots/head/head_robot.hpp"
#include "pursuit/robots/head/head_scenario.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/robots/head/head_env.hpp"

namespace pursuit {
namespace {

struct EpisodeStats {
  int steps = 0;
  int visible = 0;
  double max_tracking_error_px = 0.0;
  double sum_abs_true_x = 0.0;
};

EpisodeStats RunEpisode(const std::string& scenario, const std::string& policy_name,
                        uint64_t seed) {
  const auto config = robots::head::BuildHeadScenario(scenario, "", "test");
  sim::HeadEnv env(config);
  perception::HeadFeatureExtractor features(perception::HeadFeatureConfig{});
  auto policy = robots::head::MakeHeadBaseline(policy_name, config);
  env.Reset(seed);
  EpisodeStats stats;
  for (int t = 0; t < env.MaxSteps(); ++t) {
    const auto& reading = env.Reading();
    const auto f = features.Process(reading.image);
    learn::Matrix obs(1, learn::kHeadObservationSize);
    obs << reading.proprioception[0], reading.proprioception[1], f.x_px, f.dx_pxps,
        f.visible ? 1.0 : 0.0;
    const double action = policy->Act(obs)(0, 0);
    double true_x = 0.0;
    for (const auto& [name, value] : env.GroundTruth()) {
      if (name == "target_x_px") true_x = value;
    }
    if (f.visible) {
      ++stats.visible;
      stats.max_tracking_error_px = std::max(stats.max_tracking_error_px, std::abs(f.x_px - true_x));
    }
    stats.sum_abs_true_x += std::abs(true_x);
    ++stats.steps;
    const auto outcome = env.Step(std::vector<double>{action});
    if (outcome.truncated || outcome.terminated) break;
  }
  return stats;
}

TEST(InProcessPipeline, PerceptionFindsWhatTheSimulatorDrew) {
  const EpisodeStats s = RunEpisode("head/static", "tpm", 3);
  EXPECT_EQ(s.visible, s.steps);
  EXPECT_LT(s.max_tracking_error_px, 2.0);
}

TEST(InProcessPipeline, TpmKeepsTheSwingingTargetInView) {
  const EpisodeStats s = RunEpisode("head/swing", "tpm", 5);
  EXPECT_EQ(s.visible, s.steps);
  EXPECT_LT(s.max_tracking_error_px, 2.0);
  EXPECT_LT(s.sum_abs_true_x / s.steps, 15.0);  // mean |error| in pixels
}

}  // namespace
}  // namespace pursuit
