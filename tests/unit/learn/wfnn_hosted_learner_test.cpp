// The hosted WFNN learner's replay debt in a train.sync_replay run: updates are paid only at
// barriers (checkpoints), so a run repeats exactly. A debt that a barrier could not pay (the
// buffer still below min_replay) waits for the next barrier; it is not paid while the next
// batch's experience is still arriving.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>

#include "counter_of.hpp"
#include "pursuit/learn/hosted_learner.hpp"
#include "pursuit/learn/learner_configs.hpp"
#include "pursuit/learn/learners.hpp"

namespace pursuit::learn {
namespace {

ExperienceStep Step(uint32_t i) {
  ExperienceStep s;
  s.key = {1, 0, i};
  s.behaviour = "wfnn";
  s.observation = Eigen::VectorXd::Constant(5, 0.01 * i);
  s.action = Eigen::VectorXd::Constant(1, 0.1);
  s.reward = -1.0;
  s.next_observation = Eigen::VectorXd::Constant(5, 0.01 * (i + 1));
  return s;
}

TEST(WfnnHostedLearner, ADebtABarrierCouldNotPayWaitsForTheNextBarrier) {
  LearnerConfigs configs;  // the head's 5 values; min_replay 200, replay_ratio 10
  auto learner = FindLearner("wfnn")->host(configs);
  std::atomic<bool> stop{false};
  std::thread worker([&] {
    while (!stop) learner->Work(0.005, [&] { return stop.load(); });
  });
  const auto never = [] { return false; };
  for (uint32_t i = 0; i < 150; ++i) learner->Receive(Step(i), /*deferred=*/true, 0.0);
  learner->Checkpoint({true, 0}, never);  // the first barrier: 150 < min_replay, nothing paid
  EXPECT_EQ(CounterOf(*learner, "replay_updates"), 0.0);
  // The next batch fills the buffer; its debt and the first one's fall due at the next barrier.
  for (uint32_t i = 150; i < 300; ++i) learner->Receive(Step(i), /*deferred=*/true, 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(CounterOf(*learner, "replay_updates"), 0.0);
  const LearnerState state = learner->Checkpoint({true, 0}, never);
  EXPECT_EQ(state.updates, 3000U);
  stop = true;
  worker.join();
}

}  // namespace
}  // namespace pursuit::learn
