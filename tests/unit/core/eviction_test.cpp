#include "pursuit/core/eviction.hpp"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace pursuit::core {
namespace {

struct Entry {
  unsigned long last_used = 0;
  int frames = 0;
};

TEST(Eviction, TheLeastRecentlyUsedEntryGoesAndTheOthersStay) {
  std::map<std::string, Entry> table{{"a", {5, 0}}, {"b", {2, 0}}, {"c", {9, 0}}};
  EvictLeastRecentlyUsed(table);
  EXPECT_EQ(table.size(), 2U);
  EXPECT_EQ(table.count("b"), 0U);
  EvictLeastRecentlyUsed(table);
  EXPECT_EQ(table.count("a"), 0U);
  EXPECT_EQ(table.count("c"), 1U);
}

TEST(Eviction, TheRankingDecidesAndTiesTakeTheFirstKey) {
  // Entries with at most one frame first, then the least recently used (perception's ranking).
  std::map<std::string, Entry> table{{"a", {1, 50}}, {"b", {7, 1}}, {"c", {8, 1}}};
  const auto ranking = [](const auto& x, const auto& y) {
    const bool x_new = x.second.frames <= 1;
    const bool y_new = y.second.frames <= 1;
    return x_new != y_new ? x_new : x.second.last_used < y.second.last_used;
  };
  EvictFirst(table, ranking);
  EXPECT_EQ(table.count("b"), 0U);  // a newcomer, though "a" is older
  std::map<int, Entry> tied{{3, {4, 0}}, {1, {4, 0}}, {2, {4, 0}}};
  EvictLeastRecentlyUsed(tied);
  EXPECT_EQ(tied.count(1), 0U);
}

TEST(Eviction, AnEmptyTableStaysEmpty) {
  std::map<int, Entry> table;
  EvictLeastRecentlyUsed(table);
  EXPECT_TRUE(table.empty());
}

}  // namespace
}  // namespace pursuit::core
