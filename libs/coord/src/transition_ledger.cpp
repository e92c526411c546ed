#include "pursuit/coord/transition_ledger.hpp"

namespace pursuit::coord {

bool TransitionLedger::FirstTime(uint64_t episode_id, uint32_t attempt, uint32_t step) {
  std::vector<bool>& seen = steps_[{episode_id, attempt}];
  if (seen.size() <= step) seen.resize(static_cast<std::size_t>(step) + 1, false);
  if (seen[step]) {
    ++copies_;
    return false;
  }
  seen[step] = true;
  while (steps_.size() > max_episodes_) steps_.erase(steps_.begin());
  return true;
}

}  // namespace pursuit::coord
