// The learner's record of received transitions (coord/transition_ledger.hpp): copies are caught
// whatever the order, attempts are distinct, and memory is bounded by forgetting the oldest
// episodes.
#include <gtest/gtest.h>

#include "pursuit/coord/transition_ledger.hpp"

namespace pursuit::coord {
namespace {

TEST(TransitionLedger, SecondCopyOfAKeyIsCaughtInAnyOrder) {
  TransitionLedger ledger;
  EXPECT_TRUE(ledger.FirstTime(7, 1, 5));
  EXPECT_TRUE(ledger.FirstTime(7, 1, 0));
  EXPECT_TRUE(ledger.FirstTime(7, 1, 1023));
  EXPECT_FALSE(ledger.FirstTime(7, 1, 5));
  EXPECT_FALSE(ledger.FirstTime(7, 1, 0));
  EXPECT_TRUE(ledger.FirstTime(7, 2, 5));  // another attempt of the episode
  EXPECT_TRUE(ledger.FirstTime(8, 1, 5));
  EXPECT_EQ(ledger.Copies(), 2U);
  EXPECT_EQ(ledger.Episodes(), 3U);
}

TEST(TransitionLedger, OldestEpisodesAreForgottenBeyondTheBound) {
  TransitionLedger ledger(3);
  for (uint64_t e = 0; e < 5; ++e) EXPECT_TRUE(ledger.FirstTime(e, 1, 0));
  EXPECT_EQ(ledger.Episodes(), 3U);
  EXPECT_FALSE(ledger.FirstTime(4, 1, 0));  // still known
  EXPECT_FALSE(ledger.FirstTime(2, 1, 0));
  EXPECT_TRUE(ledger.FirstTime(0, 1, 0));   // forgotten
}

TEST(TransitionLedger, ClearForgetsEverything) {
  TransitionLedger ledger;
  ledger.FirstTime(1, 1, 1);
  ledger.Clear();
  EXPECT_EQ(ledger.Episodes(), 0U);
  EXPECT_TRUE(ledger.FirstTime(1, 1, 1));
}

}  // namespace
}  // namespace pursuit::coord
