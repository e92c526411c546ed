#include "pursuit/coord/best_checkpoint.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace pursuit::coord {
namespace {

TEST(BestCheckpoint, KeepsTheHighestScoreAndATieGoesToTheLaterCheckpoint) {
  BestCheckpoint best;
  EXPECT_FALSE(best.Best().has_value());
  EXPECT_TRUE(best.Json().is_null());
  EXPECT_TRUE(best.Offer({"ckpt-1", 0.3, 20, 900}));
  EXPECT_TRUE(best.Offer({"ckpt-2", 0.9, 40, 2000}));
  EXPECT_FALSE(best.WouldTake(0.5));
  EXPECT_TRUE(best.WouldTake(0.9));
  EXPECT_FALSE(best.Offer({"ckpt-3", 0.5, 60, 3100}));
  EXPECT_EQ(best.Best()->path, "ckpt-2");
  EXPECT_TRUE(best.Offer({"ckpt-4", 0.9, 80, 4000}));  // as good, and trained on more
  EXPECT_EQ(best.Best()->path, "ckpt-4");
  EXPECT_FALSE(best.Offer({"ckpt-5", std::numeric_limits<double>::quiet_NaN(), 100, 5000}));
  EXPECT_EQ(best.Json()["path"], "ckpt-4");
  EXPECT_EQ(best.Json()["episodes"], 80);
  EXPECT_EQ(best.Json()["env_steps"], 4000);
  EXPECT_DOUBLE_EQ(best.Json()["score"].get<double>(), 0.9);
}

TEST(BestCheckpoint, ANonFiniteFirstScoreIsNotTaken) {
  BestCheckpoint best;
  EXPECT_FALSE(best.Offer({"ckpt-1", std::numeric_limits<double>::infinity(), 20, 900}));
  EXPECT_FALSE(best.Best().has_value());
}

}  // namespace
}  // namespace pursuit::coord
