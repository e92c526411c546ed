// Perception keeps one feature extractor per episode attempt, at most kMaxExtractors. Finished
// attempts make room first: before, once that many attempts had run, the live attempts were
// the ones evicted, each frame with a fresh extractor, and tracking was lost at every step.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/services/perception_service.hpp"
#include "pursuit/services/sample_limits.hpp"
#include "pursuit/transport/participant.hpp"

namespace pursuit::services {
namespace {

constexpr transport::WriterId kSimulatorWriter = 7;

msg::SensorRow HeadFrame(uint32_t env, uint64_t episode, uint32_t step, bool terminal = false) {
  msg::SensorRow row;
  row.env_id(env);
  row.episode_id(episode);
  row.attempt(0);
  row.step(step);
  row.owner("runner-test");
  row.actor("nobody");
  row.robot("head");
  row.terminal(terminal);
  row.has_frame(true);
  row.encoding("mono8");
  row.width(160);
  row.height(120);
  row.data(std::vector<uint8_t>(160 * 120, 90));
  row.proprioception({0.0, 0.0});
  return row;
}

double Counter(const PerceptionService& p, const std::string& name) {
  for (const auto& [key, value] : p.CountersNow()) {
    if (key == name) return value;
  }
  return -1.0;
}

// Two attempts started together, their frames interleaved as two slots of a simulator send
// them; true when every frame got features and both attempts kept their one extractor.
bool TwoLiveAttemptsKeepTheirExtractors(PerceptionService& perception, uint64_t first_episode) {
  const double made = Counter(perception, "extractors_made");
  for (uint32_t step = 0; step < 10; ++step) {
    for (uint32_t env : {1U, 2U}) {
      const auto row =
          perception.Process(HeadFrame(env, first_episode + env, step), kSimulatorWriter);
      if (!row || !row->has_features()) return false;
    }
  }
  return Counter(perception, "extractors_made") == made + 2;
}

TEST(PerceptionExtractors, LiveAttemptsKeepTheirExtractorsAfterMoreAttemptsThanTheTableHolds) {
  transport::Participant participant({170, "perception-extractors-test"});
  PerceptionService perception(participant, PerceptionOptions{});
  const uint64_t finished = kMaxExtractors + 44;
  for (uint64_t e = 0; e < finished; ++e) {
    ASSERT_TRUE(perception.Process(HeadFrame(0, e, 0), kSimulatorWriter).has_value());
    ASSERT_TRUE(perception.Process(HeadFrame(0, e, 1, true), kSimulatorWriter).has_value());
  }
  EXPECT_EQ(Counter(perception, "extractors_made"), static_cast<double>(finished));
  EXPECT_TRUE(TwoLiveAttemptsKeepTheirExtractors(perception, 1000));

  // A finished attempt's last frame again, or a frame after it, is refused as out of order
  // (while its entry is still kept).
  const double out_of_order = Counter(perception, "out_of_order_frames");
  EXPECT_FALSE(perception.Process(HeadFrame(0, finished - 1, 1, true), kSimulatorWriter));
  EXPECT_FALSE(perception.Process(HeadFrame(0, finished - 1, 2), kSimulatorWriter));
  EXPECT_EQ(Counter(perception, "out_of_order_frames"), out_of_order + 2);
}

TEST(PerceptionExtractors, AttemptsStoppedWithoutATerminalFrameMakeRoomOnceIdle) {
  transport::Participant participant({170, "perception-extractors-test"});
  PerceptionOptions options;
  options.attempt_idle_s = 0.2;
  PerceptionService perception(participant, options);
  // A table full of attempts that took two frames each and were stopped by their runner.
  for (uint64_t e = 0; e < kMaxExtractors; ++e) {
    ASSERT_TRUE(perception.Process(HeadFrame(0, e, 0), kSimulatorWriter).has_value());
    ASSERT_TRUE(perception.Process(HeadFrame(0, e, 1), kSimulatorWriter).has_value());
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_TRUE(TwoLiveAttemptsKeepTheirExtractors(perception, 1000));
}

TEST(PerceptionExtractors, AFramelessTerminalRowFinishesItsAttemptOnlyFromItsSimulator) {
  transport::Participant participant({170, "perception-extractors-test"});
  PerceptionService perception(participant, PerceptionOptions{});
  ASSERT_TRUE(perception.Process(HeadFrame(0, 1, 0), kSimulatorWriter).has_value());
  ASSERT_TRUE(perception.Process(HeadFrame(0, 1, 1), kSimulatorWriter).has_value());
  // The simulator rejected step 1's action and ended the episode with a row without a frame.
  msg::SensorRow failed = HeadFrame(0, 1, 2, true);
  failed.has_frame(false);
  failed.data({});
  // Another writer's says nothing: the attempt goes on.
  ASSERT_TRUE(perception.Process(failed, kSimulatorWriter + 1).has_value());
  ASSERT_TRUE(perception.Process(HeadFrame(0, 1, 2), kSimulatorWriter).has_value());
  failed.step(3);
  ASSERT_TRUE(perception.Process(failed, kSimulatorWriter).has_value());  // passed on as it is
  // The attempt is over: a frame for the step it ended on, or any later one, is refused.
  const double out_of_order = Counter(perception, "out_of_order_frames");
  EXPECT_FALSE(perception.Process(HeadFrame(0, 1, 3), kSimulatorWriter).has_value());
  EXPECT_FALSE(perception.Process(HeadFrame(0, 1, 4), kSimulatorWriter).has_value());
  EXPECT_EQ(Counter(perception, "out_of_order_frames"), out_of_order + 2);
}

}  // namespace
}  // namespace pursuit::services
