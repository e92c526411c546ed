#include "pursuit/coord/episode_scheduler.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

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

// A start lost on the way to the runner: the attempt is re-run at once on a free slot, with the
// next attempt number, without benching its simulator; a stale key changes nothing.
TEST(EpisodeScheduler, ARestartedAttemptRunsAgainAtOnceWithoutBenchingItsSimulator) {
  EpisodeScheduler s(15.0);
  s.AddSimulator("sim", 1);
  s.Enqueue(Spec(4));
  const auto a = s.Assign(0.0);
  ASSERT_EQ(a.size(), 1U);
  EXPECT_FALSE(s.Restart(a[0].env_id, {4, 1}).has_value());  // not the attempt running there
  EXPECT_FALSE(s.Restart(a[0].env_id + 1, {4, 0}).has_value());
  for (uint32_t attempt = 0; attempt < 3; ++attempt) {
    const auto given_up = s.Restart(a[0].env_id, {4, attempt});
    ASSERT_TRUE(given_up.has_value());
    EXPECT_EQ(given_up->attempt, attempt);
    const auto again = s.Assign(0.1);  // no lease to wait out
    ASSERT_EQ(again.size(), 1U);
    EXPECT_EQ(again[0].spec.episode_id, 4U);
    EXPECT_EQ(again[0].attempt, attempt + 1);
  }
  EXPECT_TRUE(s.TakeBenched().empty());
  EXPECT_FALSE(s.Benched("sim", 0.2));
  EXPECT_EQ(s.ExpiredSinceFinish(), 3U);
  EXPECT_FALSE(s.StalledEverywhere());
  s.Restart(a[0].env_id, {4, 3});
  EXPECT_TRUE(s.StalledEverywhere());  // a start lost every time still ends the run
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


// "mute" is alive but none of its attempts ever gives a sample; "ok" serves. Two rounds of
// expired attempts on both slots bench "mute": the retries then wait for "ok".
TEST(EpisodeScheduler, ASimulatorWhoseAttemptsStaySilentIsBenchedAndItsRetriesGoElsewhere) {
  EpisodeScheduler s(1.0);
  s.AddSimulator("mute", 2);
  s.AddSimulator("ok", 1);
  for (uint64_t i = 0; i < 4; ++i) s.Enqueue(Spec(i));
  auto a = s.Assign(0.0);  // mute: 0, 1; ok: 2
  ASSERT_EQ(a.size(), 3U);
  s.Touch(a[2].env_id, {2, 0}, 0.9);
  EXPECT_EQ(s.ExpireLeases(1.5).size(), 2U);  // mute's first round
  EXPECT_TRUE(s.TakeBenched().empty());
  auto b = s.Assign(1.5);  // the retries go to mute's free slots once more
  ASSERT_EQ(b.size(), 2U);
  EXPECT_EQ(b[0].simulator_id, "mute");
  s.Touch(a[2].env_id, {2, 0}, 1.8);
  EXPECT_EQ(s.ExpireLeases(2.6).size(), 2U);  // its second round: benched
  EXPECT_EQ(s.TakeBenched(), std::vector<std::string>{"mute"});
  EXPECT_TRUE(s.TakeBenched().empty());
  EXPECT_TRUE(s.Benched("mute", 2.6));
  EXPECT_TRUE(s.Assign(2.6).empty());  // mute's slots are free, but take nothing
  s.Finish(a[2].env_id, {2, 0});
  const auto c = s.Assign(2.7);
  ASSERT_EQ(c.size(), 1U);
  EXPECT_EQ(c[0].simulator_id, "ok");
  EXPECT_EQ(c[0].attempt, 2U);  // the oldest work first
  // After kBenchLeases leases mute is tried again, and one more silent attempt benches it again.
  const double later = 2.6 + EpisodeScheduler::kBenchLeases * 1.0 + 0.1;
  EXPECT_FALSE(s.Benched("mute", later));
  const auto d = s.Assign(later);
  ASSERT_EQ(d.size(), 2U);
  EXPECT_EQ(d[0].simulator_id, "mute");
  EXPECT_EQ(s.ExpireLeases(later + 1.5).size(), 3U);  // ok's episode too: its first stall
  EXPECT_EQ(s.TakeBenched(), std::vector<std::string>{"mute"});
}

// Samples alone do not clear it: a simulator whose first frame arrives and then no more (the
// actions to it never matched) stalls as surely as a silent one. A finished episode clears it.
TEST(EpisodeScheduler, OneFinishedEpisodeClearsASimulatorsExpiredAttempts) {
  EpisodeScheduler s(1.0);
  s.AddSimulator("slow", 1);
  s.AddSimulator("ok", 1);
  for (uint64_t i = 0; i < 4; ++i) s.Enqueue(Spec(i));
  auto a = s.Assign(0.0);
  s.Touch(a[0].env_id, {a[0].spec.episode_id, 0}, 0.5);  // heard, then nothing
  s.Touch(a[1].env_id, {a[1].spec.episode_id, 0}, 0.5);
  ASSERT_EQ(s.ExpireLeases(1.6).size(), 2U);  // one stalled attempt each
  auto b = s.Assign(1.6);
  ASSERT_EQ(b.size(), 2U);
  s.Finish(b[0].env_id, {b[0].spec.episode_id, b[0].attempt});  // slow finishes one
  s.Finish(b[1].env_id, {b[1].spec.episode_id, b[1].attempt});
  auto c = s.Assign(1.7);
  ASSERT_EQ(c.size(), 2U);
  ASSERT_EQ(s.ExpireLeases(2.8).size(), 2U);  // a stall again: one in a row, not two
  EXPECT_TRUE(s.TakeBenched().empty());
  EXPECT_FALSE(s.Benched("slow", 2.8));
}

TEST(EpisodeScheduler, AttemptsThatAreHeardButNeverFinishBenchTheirSimulator) {
  EpisodeScheduler s(1.0);
  s.AddSimulator("stuck", 1);
  s.AddSimulator("ok", 1);
  for (uint64_t i = 0; i < 3; ++i) s.Enqueue(Spec(i));
  double t = 0.0;
  for (int round = 0; round < 2; ++round) {
    const auto a = s.Assign(t);
    for (const auto& x : a) {
      if (x.simulator_id == "stuck") s.Touch(x.env_id, {x.spec.episode_id, x.attempt}, t + 0.5);
      if (x.simulator_id == "ok") s.Finish(x.env_id, {x.spec.episode_id, x.attempt});
    }
    s.ExpireLeases(t + 1.6);
    t += 1.6;
  }
  EXPECT_EQ(s.TakeBenched(), std::vector<std::string>{"stuck"});
}

TEST(EpisodeScheduler, WhenEverySimulatorIsBenchedAllAreTriedStill) {
  EpisodeScheduler s(1.0);
  s.AddSimulator("a", 1);
  s.AddSimulator("b", 1);
  for (uint64_t i = 0; i < 2; ++i) s.Enqueue(Spec(i));
  double t = 0.0;
  for (int round = 0; round < 2; ++round, t += 1.5) {
    ASSERT_EQ(s.Assign(t).size(), 2U);
    ASSERT_EQ(s.ExpireLeases(t + 1.1).size(), 2U);
  }
  EXPECT_EQ(s.TakeBenched().size(), 2U);
  EXPECT_TRUE(s.Benched("a", t) && s.Benched("b", t));
  EXPECT_EQ(s.Assign(t).size(), 2U);  // a perception that is down stalls them all alike
  EXPECT_FALSE(s.StalledEverywhere());  // 4 expired attempts on 2 slots
  for (int round = 0; round < 2; ++round, t += 1.5) {
    ASSERT_EQ(s.ExpireLeases(t + 1.1).size(), 2U);
    ASSERT_EQ(s.Assign(t + 1.1).size(), 2U);
  }
  EXPECT_TRUE(s.StalledEverywhere());  // 8: nothing is being done anywhere
  const auto running = s.ExpireLeases(t + 2.0);
  s.Assign(t + 2.0);
  EXPECT_EQ(running.size(), 2U);
}

TEST(EpisodeScheduler, AFinishedEpisodeAnywhereEndsTheStallCount) {
  EpisodeScheduler s(1.0);
  s.AddSimulator("a", 1);
  for (uint64_t i = 0; i < 2; ++i) s.Enqueue(Spec(i));
  double t = 0.0;
  for (int round = 0; round < 3; ++round, t += 1.5) {
    s.Assign(t);
    s.ExpireLeases(t + 1.1);
  }
  EXPECT_EQ(s.ExpiredSinceFinish(), 3U);
  const auto a = s.Assign(t);
  ASSERT_EQ(a.size(), 1U);
  s.Finish(a[0].env_id, {a[0].spec.episode_id, a[0].attempt});
  EXPECT_EQ(s.ExpiredSinceFinish(), 0U);
  EXPECT_FALSE(s.StalledEverywhere());
}

TEST(EpisodeScheduler, ASimulatorThatComesBackStartsWithACleanRecord) {
  EpisodeScheduler s(1.0);
  s.AddSimulator("x", 1);
  s.AddSimulator("y", 1);
  for (uint64_t i = 0; i < 2; ++i) s.Enqueue(Spec(i));
  auto a = s.Assign(0.0);
  s.Touch(a[1].env_id, {a[1].spec.episode_id, 0}, 0.5);
  s.ExpireLeases(1.1);
  s.Assign(1.1);
  s.Touch(a[1].env_id, {a[1].spec.episode_id, 0}, 1.5);
  s.ExpireLeases(2.2);
  ASSERT_TRUE(s.Benched("x", 2.2));
  s.RemoveSimulator("x");
  s.AddSimulator("x", 1);
  EXPECT_FALSE(s.Benched("x", 2.2));
}

}  // namespace
}  // namespace pursuit::coord
