#include "pursuit/coord/episode_scheduler.hpp"

#include <gtest/gtest.h>

namespace pursuit::coord {
namespace {

EpisodeSpec Spec(uint64_t id) { return EpisodeSpec{id, 100 + id, "head/swing", "", "tpm"}; }

TEST(EpisodeScheduler, FillsEveryFreeSlotInDiscoveryOrder) {
  EpisodeScheduler s(5.0);
  s.AddSimulator("simA", 2);
  s.AddSimulator("simB", 1);
  s.AddSimulator("simA", 2);  // idempotent
  for (uint64_t i = 0; i < 5; ++i) s.Enqueue(Spec(i));
  const auto a = s.Assign(0.0);
  ASSERT_EQ(a.size(), 3U);
  EXPECT_EQ(a[0].simulator_id, "simA");
  EXPECT_EQ(a[1].slot, 1U);
  EXPECT_EQ(a[2].simulator_id, "simB");
  EXPECT_EQ(s.Pending(), 2U);
  EXPECT_TRUE(s.Assign(0.1).empty());
  s.Finish(a[1].env_id, {a[1].spec.episode_id, 0});
  const auto b = s.Assign(0.2);
  ASSERT_EQ(b.size(), 1U);
  EXPECT_EQ(b[0].env_id, a[1].env_id);
  EXPECT_EQ(b[0].spec.episode_id, 3U);
}

TEST(EpisodeScheduler, ExpiredLeaseRequeuesWithNextAttempt) {
  EpisodeScheduler s(1.0);
  s.AddSimulator("sim", 1);
  s.Enqueue(Spec(7));
  auto a = s.Assign(0.0);
  s.Touch(a[0].env_id, {7, 0}, 0.8);
  EXPECT_TRUE(s.ExpireLeases(1.5).empty());  // renewed at 0.8 until 1.8
  s.Touch(a[0].env_id, {7, 5}, 1.7);         // another attempt does not renew
  const auto expired = s.ExpireLeases(1.9);
  ASSERT_EQ(expired.size(), 1U);
  const auto retry = s.Assign(2.0);
  ASSERT_EQ(retry.size(), 1U);
  EXPECT_EQ(retry[0].spec.episode_id, 7U);
  EXPECT_EQ(retry[0].attempt, 1U);
  EXPECT_EQ(retry[0].spec.seed, 107U);  // same episode, same seed
}

TEST(EpisodeScheduler, RemovedSimulatorsEpisodesMoveElsewhere) {
  EpisodeScheduler s(10.0);
  s.AddSimulator("dead", 1);
  s.Enqueue(Spec(1));
  s.Assign(0.0);
  EXPECT_EQ(s.RemoveSimulator("dead").size(), 1U);
  s.AddSimulator("alive", 1);
  const auto a = s.Assign(0.1);
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0].simulator_id, "alive");
  EXPECT_EQ(a[0].attempt, 1U);
  s.Finish(a[0].env_id, {1, 1});
  EXPECT_TRUE(s.Idle());
}

}  // namespace
}  // namespace pursuit::coord
