#include "pursuit/core/seeding.hpp"

#include <gtest/gtest.h>

#include <set>

namespace pursuit::core {
namespace {

TEST(Seeding, EpisodeSeedsDependOnRunEpisodeAndStream) {
  EXPECT_EQ(EpisodeSeed(1, 2, 3), EpisodeSeed(1, 2, 3));
  std::set<uint64_t> seen;
  for (uint64_t run = 0; run < 4; ++run) {
    for (uint64_t ep = 0; ep < 50; ++ep) {
      for (uint64_t stream = 0; stream < 3; ++stream) seen.insert(EpisodeSeed(run, ep, stream));
    }
  }
  EXPECT_EQ(seen.size(), 4U * 50U * 3U);
}

TEST(Seeding, RngIsReproducible) {
  auto a = EpisodeRng(7, 11);
  auto b = EpisodeRng(7, 11);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a(), b());
}

}  // namespace
}  // namespace pursuit::core
