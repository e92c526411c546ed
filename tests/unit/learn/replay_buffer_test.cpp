#include "pursuit/learn/replay_buffer.hpp"

#include <gtest/gtest.h>

#include <set>

namespace pursuit::learn {
namespace {

ReplayTransition Make(double reward) {
  return {Eigen::VectorXd::Constant(2, reward), Eigen::VectorXd::Constant(1, reward), reward,
          Eigen::VectorXd::Constant(2, reward + 1), false};
}

TEST(ReplayBuffer, WrapsAtCapacityOverwritingTheOldest) {
  ReplayBuffer buffer(3);
  for (int i = 0; i < 3; ++i) buffer.Add(Make(i));
  EXPECT_EQ(buffer.Size(), 3u);
  EXPECT_EQ(buffer.NextSlot(), 0u);
  buffer.Add(Make(3));  // overwrites 0
  buffer.Add(Make(4));  // overwrites 1
  EXPECT_EQ(buffer.Size(), 3u);
  EXPECT_EQ(buffer.NextSlot(), 2u);
  std::multiset<double> rewards;
  for (std::size_t i = 0; i < buffer.Size(); ++i) rewards.insert(buffer.Slot(i).reward);
  EXPECT_EQ(rewards, (std::multiset<double>{2.0, 3.0, 4.0}));
  EXPECT_EQ(buffer.Slot(0).reward, 3.0);
  EXPECT_EQ(buffer.Slot(2).reward, 2.0);
}

TEST(ReplayBuffer, SamplesEveryStoredTransitionReproducibly) {
  ReplayBuffer buffer(5);
  for (int i = 0; i < 5; ++i) buffer.Add(Make(i));
  std::mt19937_64 a(42), b(42);
  std::set<double> seen;
  for (int i = 0; i < 200; ++i) {
    const double ra = buffer.Sample(a).reward;
    EXPECT_EQ(ra, buffer.Sample(b).reward);
    seen.insert(ra);
  }
  EXPECT_EQ(seen.size(), 5u);
}

TEST(ReplayBuffer, RejectsBadCapacityAndSlots) {
  EXPECT_THROW(ReplayBuffer(0), std::invalid_argument);
  std::mt19937_64 rng(1);
  EXPECT_THROW(ReplayBuffer(2).Sample(rng), std::logic_error);
  std::vector<ReplayTransition> three{Make(0), Make(1), Make(2)};
  EXPECT_THROW(ReplayBuffer::FromSlots(2, 0, three), std::invalid_argument);
  EXPECT_THROW(ReplayBuffer::FromSlots(5, 1, three), std::invalid_argument);
  const ReplayBuffer ok = ReplayBuffer::FromSlots(3, 1, three);
  EXPECT_EQ(ok.NextSlot(), 1u);
}

}  // namespace
}  // namespace pursuit::learn
