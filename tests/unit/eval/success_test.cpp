// Success over repeats: per-repeat rates, their mean and population standard deviation.
#include "pursuit/eval/success.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace pursuit::eval {
namespace {

TEST(Success, RatesMeanAndPopulationStd) {
  EXPECT_DOUBLE_EQ(SuccessRate(3, 4), 0.75);
  EXPECT_EQ(SuccessRate(0, 0), 0.0);  // a repeat without episodes
  const SuccessOverRepeats s = SummariseSuccess({1.0, 0.5});
  EXPECT_DOUBLE_EQ(s.mean, 0.75);
  EXPECT_DOUBLE_EQ(s.std_dev, 0.25);  // divided by R = 2, not R - 1
  const SuccessOverRepeats none = SummariseSuccess({});
  EXPECT_EQ(none.mean, 0.0);
  EXPECT_EQ(none.std_dev, 0.0);
}

TEST(Success, NonFiniteValuesAreNullInJson) {
  EXPECT_TRUE(NumberOrNull(std::numeric_limits<double>::quiet_NaN()).is_null());
  EXPECT_TRUE(NumberOrNull(INFINITY).is_null());
  EXPECT_EQ(NumberOrNull(0.5), 0.5);
}

}  // namespace
}  // namespace pursuit::eval
