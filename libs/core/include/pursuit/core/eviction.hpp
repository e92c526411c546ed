#pragma once
// Bounded tables of per-attempt state (perception's extractors, the learner's episode commands)
// make room for a newcomer by erasing one entry: the one their ranking puts first. A linear scan,
// once per newcomer at capacity: the tables hold a few hundred entries and a newcomer at
// capacity is a flood, not the hot path.

#include <algorithm>

namespace pursuit::core {

// Erases the entry of `table` (a map) that `goes_before(a, b)` ranks first; nothing when empty.
template <class Map, class GoesBefore>
void EvictFirst(Map& table, GoesBefore goes_before) {
  const auto victim = std::min_element(table.begin(), table.end(), goes_before);
  if (victim != table.end()) table.erase(victim);
}

// Erases the entry whose value's `last_used` tick is the smallest.
template <class Map>
void EvictLeastRecentlyUsed(Map& table) {
  EvictFirst(table, [](const auto& a, const auto& b) {
    return a.second.last_used < b.second.last_used;
  });
}

}  // namespace pursuit::core
