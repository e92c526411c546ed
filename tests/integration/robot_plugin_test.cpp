// A robot registered from the test tree runs through the real services, over DDS: the simulator
// builds its Env, perception its feature extractor, the learner its baseline, the evaluator its
// evaluation, none of them naming it.
#include <gtest/gtest.h>

#include <thread>

#include "../unit/robots/toy_robot.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/episode_runner.hpp"
#include "pursuit/services/evaluator_service.hpp"
#include "pursuit/services/learner_service.hpp"
#include "pursuit/services/perception_service.hpp"
#include "pursuit/services/simulator_service.hpp"
#include "pursuit/services/topics.hpp"
#include "hosted_service.hpp"

namespace pursuit::services {
namespace {

using testing::Hosted;

TEST(RobotPlugin, AToyRobotRunsThroughTheServices) {
  robots::Robots().Add(std::make_unique<testing::ToyRobot>());  // before the services start
  transport::Participant p({210, "toy-robot-test"});
  PeerDirectory peers(p);
  Hosted sim(std::make_unique<SimulatorService>(p, SimulatorOptions{"toy-sim", 2}));
  Hosted perception(std::make_unique<PerceptionService>(p, PerceptionOptions{}));
  Hosted learner(std::make_unique<LearnerService>(p, LearnerOptions{}));
  Hosted evaluator(std::make_unique<EvaluatorService>(p, EvaluatorOptions{}));
  WaitForServices(peers, {"simulator", "perception", "learner", "evaluator"}, 60.0);

  // Training-style episodes answered by the learner with the toy's baseline.
  EpisodeRunner runner(p, peers, RunnerOptions{topics::kLearnerActor, 15.0, 120.0});
  std::vector<coord::EpisodeSpec> specs;
  for (uint64_t id = 1; id <= 4; ++id) specs.push_back({id, 100 + id, "toy/reach", "", "toy-pd"});
  std::vector<coord::CompletedEpisode> done;
  const std::atomic<bool> stop{false};
  runner.Run(specs, [&](coord::CompletedEpisode&& e) { done.push_back(std::move(e)); }, stop);
  ASSERT_EQ(done.size(), 4U);
  int successes = 0;
  for (const auto& e : done) {
    EXPECT_FALSE(e.failed) << e.failure;
    EXPECT_EQ(e.transitions.size(), static_cast<size_t>(testing::kToySteps));
    EXPECT_EQ(e.transitions.front().observation.size(), 2U);  // the toy's extractor
    successes += e.success ? 1 : 0;
  }
  EXPECT_GE(successes, 3);

  // The evaluator runs and summarises it through the toy's Evaluation.
  const nlohmann::json result = RequestEvaluation(p, "toy-client", "toy-pd", "toy/reach", "", 4,
                                                  1, 7, 120.0);
  EXPECT_EQ(result.value("episodes", 0), 4) << result.dump();
  EXPECT_GE(result.value("success_mean", 0.0), 0.75) << result.dump();
}

}  // namespace
}  // namespace pursuit::services
