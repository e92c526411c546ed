// Perception opens the learner's observation route at start-up. The learner and the coordinator
// both read that route, and only the learner answers it: with a writer made at the first frame,
// a coordinator whose reader matched after the writer's history (kBatchDepth batches) had moved
// on never saw the first steps of the run's first episodes, and re-ran them (CI, 2026-12-22: 132
// steps the PPO learner had acted on were lost). The coordinator now reads the learner's rows
// from perception's gathered copy of them (topics::WatchTopic), whose writer is also made at
// start-up for the same reason.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "pursuit/core/clock.hpp"
#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/services/perception_service.hpp"
#include "pursuit/services/topics.hpp"
#include "pursuit/transport/participant.hpp"
#include "pursuit/transport/reader.hpp"
#include "../../integration/hosted_service.hpp"

namespace pursuit::services {
namespace {

TEST(PerceptionRoutes, TheLearnersRouteHasAWriterBeforeTheFirstFrame) {
  transport::Participant p({150, "perception-routes-test"});
  testing::Hosted perception(std::make_unique<PerceptionService>(p, PerceptionOptions{}));
  transport::Reader<msg::ObservationBatchPubSubType> learners(
      p, topics::ObservationTopic(topics::kLearnerActor), transport::Purpose::kRouted,
      [](std::vector<msg::ObservationBatch>&&, std::vector<transport::WriterId>&&) {});
  transport::Reader<msg::ObservationBatchPubSubType> others(
      p, topics::ObservationTopic("evaluator-x"), transport::Purpose::kRouted,
      [](std::vector<msg::ObservationBatch>&&, std::vector<transport::WriterId>&&) {});
  transport::Reader<msg::ObservationBatchPubSubType> watcher(
      p, topics::WatchTopic(topics::kLearnerActor), transport::Purpose::kRouted,
      [](std::vector<msg::ObservationBatch>&&, std::vector<transport::WriterId>&&) {});
  // No simulator is on the domain: nothing was ever written to any route.
  const double until = core::MonotonicSeconds() + 30.0;
  while ((learners.MatchedWriters() < 1 || watcher.MatchedWriters() < 1) &&
         core::MonotonicSeconds() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_GE(learners.MatchedWriters(), 1);
  EXPECT_GE(watcher.MatchedWriters(), 1);
  // Any other actor's route is made when its first batch is written.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(others.MatchedWriters(), 0);
}

}  // namespace
}  // namespace pursuit::services
