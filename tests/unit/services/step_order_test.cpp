// The rule the runner, perception and the learner apply to an attempt's rows: one per step, in
// step order, from the writer of the first row taken.
#include "pursuit/services/step_order.hpp"

#include <gtest/gtest.h>

namespace pursuit::services {
namespace {

TEST(StepOrder, TakesStepsInOrderFromTheWriterOfTheFirst) {
  StepOrder order;
  EXPECT_TRUE(order.NothingTaken());
  EXPECT_TRUE(order.IsNext(0));
  EXPECT_FALSE(order.IsNext(1));  // a skipped step
  EXPECT_TRUE(order.FromItsWriter(7));
  order.Take(0, 7);
  EXPECT_FALSE(order.NothingTaken());
  EXPECT_TRUE(order.IsRepeat(0));
  EXPECT_TRUE(order.IsNext(1));
  EXPECT_TRUE(order.FromItsWriter(7));
  EXPECT_FALSE(order.FromItsWriter(8));  // another writer, once one row is taken
  EXPECT_EQ(order.Next(), 1u);
}

TEST(StepOrder, AnAttemptTakenMidWayStartsAtItsFirstRow) {
  StepOrder order(12);
  EXPECT_TRUE(order.IsNext(12));
  EXPECT_TRUE(order.IsRepeat(11));
  order.Take(12, 3);
  EXPECT_TRUE(order.IsNext(13));
}

TEST(StepOrder, AClosedAttemptTakesNoNextRow) {
  StepOrder order;
  order.Take(0, 1);
  order.CloseAt(100000);
  EXPECT_FALSE(order.IsNext(1));
  EXPECT_TRUE(order.IsRepeat(1));
}

}  // namespace
}  // namespace pursuit::services
