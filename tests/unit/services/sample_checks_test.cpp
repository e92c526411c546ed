// What services check in samples from the domain (sample_limits.hpp, attempt_history.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "pursuit/services/attempt_history.hpp"
#include "pursuit/services/sample_limits.hpp"

namespace pursuit::services {
namespace {

TEST(AttemptHistory, EachAttemptOfARunsEpisodeStartsOnceAndOnlyLaterOnesFollow) {
  AttemptHistory h;
  EXPECT_TRUE(h.Fresh("run-a", 7, 0));
  EXPECT_FALSE(h.Fresh("run-a", 7, 0));  // the same attempt again
  EXPECT_TRUE(h.Fresh("run-a", 7, 2));   // a re-run (attempts may skip)
  EXPECT_FALSE(h.Fresh("run-a", 7, 1));  // older than one started
  EXPECT_TRUE(h.Fresh("run-b", 7, 0));   // another run's episode 7
  EXPECT_TRUE(h.Fresh("run-a", 8, 0));
}

TEST(AttemptHistory, RemembersAtMostTheLimitAndForgetsTheOldestFirst) {
  AttemptHistory h;
  for (uint64_t e = 0; e <= kMaxTrackedEnvs; ++e) ASSERT_TRUE(h.Fresh("run", e, 0));
  EXPECT_TRUE(h.Fresh("run", 0, 0));  // forgotten: the first of kMaxTrackedEnvs + 1
  EXPECT_FALSE(h.Fresh("run", kMaxTrackedEnvs, 0));  // the newest is still known
}

TEST(SampleLimits, AllFiniteRefusesNaNAndInfinity) {
  EXPECT_TRUE(AllFinite(std::vector<float>{}));
  EXPECT_TRUE(AllFinite(std::vector<float>{0.0F, -1e30F}));
  EXPECT_FALSE(AllFinite(std::vector<float>{0.0F, std::numeric_limits<float>::quiet_NaN()}));
  EXPECT_FALSE(AllFinite(std::vector<double>{std::numeric_limits<double>::infinity()}));
}

TEST(SampleLimits, RefusalsAreLoggedTenTimesThenEveryThousandth) {
  int logged = 0;
  for (uint64_t n = 1; n <= 5000; ++n) logged += LogThisRefusal(n) ? 1 : 0;
  EXPECT_EQ(logged, 10 + 5);  // 1..10, then 1000, 2000, ..., 5000
}

}  // namespace
}  // namespace pursuit::services
