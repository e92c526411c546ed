#include "pursuit/coord/transition_assembler.hpp"

#include <gtest/gtest.h>

namespace pursuit::coord {
namespace {

StepObservation Obs(float v) { return StepObservation{{v}, true, false}; }
StepAction Act(float v) { return StepAction{{v}, "tpm"}; }
StepReward Rew(double r, bool last = false) {
  StepReward out;
  out.reward = r;
  out.truncated = last;
  return out;
}

TEST(TransitionAssembler, JoinsStreamsArrivingInAnyOrder) {
  TransitionAssembler a;
  const EpisodeKey k{3, 0};
  a.Expect(k, 1);
  a.AddReward(k, 1, Rew(-2.0, true));
  a.AddObservation(k, 2, Obs(20));
  a.AddAction(k, 1, Act(11));
  a.AddObservation(k, 0, Obs(0));
  a.AddAction(k, 0, Act(1));
  EXPECT_TRUE(a.TakeCompleted().empty());
  a.AddReward(k, 0, Rew(-1.0));
  EXPECT_TRUE(a.TakeCompleted().empty());  // observation 1 still missing
  a.AddObservation(k, 1, Obs(10));
  auto done = a.TakeCompleted();
  ASSERT_EQ(done.size(), 1U);
  const auto& ep = done[0];
  ASSERT_EQ(ep.transitions.size(), 2U);
  EXPECT_EQ(ep.transitions[0].observation, std::vector<float>{0});
  EXPECT_EQ(ep.transitions[0].next_observation, std::vector<float>{10});
  EXPECT_EQ(ep.transitions[1].action, std::vector<float>{11});
  EXPECT_TRUE(ep.transitions[1].truncated);
  EXPECT_DOUBLE_EQ(ep.total_reward, -3.0);
  EXPECT_EQ(ep.observations.size(), 3U);
  EXPECT_EQ(a.Open(), 0U);
}

TEST(TransitionAssembler, StreamsEachTransitionOnceAsSoonAsItIsComplete) {
  TransitionAssembler a;
  a.SetStreaming(true);
  const EpisodeKey k{5, 1};
  a.Expect(k, 2);
  a.AddObservation(k, 0, Obs(0));
  a.AddAction(k, 0, Act(1));
  a.AddReward(k, 0, Rew(0.5));
  EXPECT_TRUE(a.TakeStreamed().empty());  // next observation missing
  a.AddAction(k, 1, Act(2));
  a.AddReward(k, 1, Rew(0.25));
  a.AddObservation(k, 2, Obs(20));
  EXPECT_TRUE(a.TakeStreamed().empty());  // step 0 first: observation 1 still missing
  a.AddObservation(k, 1, Obs(10));
  auto ready = a.TakeStreamed();
  ASSERT_EQ(ready.size(), 2U);
  EXPECT_EQ(ready[0].step, 0U);
  EXPECT_EQ(ready[0].next_observation, std::vector<float>{10});
  EXPECT_EQ(ready[1].step, 1U);
  EXPECT_EQ(ready[1].attempt, 1U);
  a.AddAction(k, 2, Act(3));
  a.AddReward(k, 2, Rew(1.0, true));
  a.AddObservation(k, 3, Obs(30));
  ready = a.TakeStreamed();
  ASSERT_EQ(ready.size(), 1U);
  EXPECT_TRUE(ready[0].truncated);
  auto done = a.TakeCompleted();
  ASSERT_EQ(done.size(), 1U);
  EXPECT_EQ(done[0].transitions.size(), 3U);  // the episode still lists every transition
  EXPECT_TRUE(a.TakeStreamed().empty());
}

TEST(TransitionAssembler, DoesNotStreamWithoutStreamingOrAfterAFailure) {
  TransitionAssembler a;
  const EpisodeKey k{6, 0};
  a.Expect(k, 1);
  a.AddObservation(k, 0, Obs(0));
  a.AddAction(k, 0, Act(1));
  a.AddReward(k, 0, Rew(0.5));
  a.AddObservation(k, 1, Obs(1));
  EXPECT_TRUE(a.TakeStreamed().empty());
  a.SetStreaming(true);
  const EpisodeKey f{7, 0};
  a.Expect(f, 2);
  a.AddObservation(f, 0, Obs(0));
  a.AddAction(f, 0, Act(1));
  StepReward bad;
  bad.status = 1;
  a.AddReward(f, 0, bad);
  a.AddObservation(f, 1, Obs(1));
  EXPECT_TRUE(a.TakeStreamed().empty());
}

TEST(TransitionAssembler, DropsDuplicatesAndStaleAttempts) {
  TransitionAssembler a;
  a.Expect({1, 1}, 0);
  a.AddObservation({1, 0}, 0, Obs(0));  // old attempt
  a.AddObservation({9, 0}, 0, Obs(0));  // never opened
  a.AddObservation({1, 1}, 0, Obs(0));
  a.AddObservation({1, 1}, 0, Obs(5));  // duplicate step
  EXPECT_EQ(a.Stale(), 2U);
  EXPECT_EQ(a.Duplicates(), 1U);
  a.AddAction({1, 1}, 0, Act(0));
  a.AddReward({1, 1}, 0, Rew(0, true));
  a.AddObservation({1, 1}, 1, Obs(1));
  auto done = a.TakeCompleted();
  ASSERT_EQ(done.size(), 1U);
  EXPECT_EQ(done[0].transitions[0].observation, std::vector<float>{0});  // first one kept
}

TEST(TransitionAssembler, ErrorStatusFailsTheEpisodeWithoutCommitting) {
  TransitionAssembler a;
  a.Expect({2, 0}, 0);
  a.AddObservation({2, 0}, 0, Obs(0));
  StepReward r;
  r.status = 1;
  r.status_detail = "non-finite action";
  a.AddReward({2, 0}, 0, r);
  auto done = a.TakeCompleted();
  ASSERT_EQ(done.size(), 1U);
  EXPECT_TRUE(done[0].failed);
  EXPECT_EQ(done[0].failure, "non-finite action");
  EXPECT_TRUE(done[0].transitions.empty());
}

}  // namespace
}  // namespace pursuit::coord
