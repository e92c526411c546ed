#pragma once
// The episode attempts a service has been told to start, per run (owner id) and episode, so that
// a command for an attempt already started, or an older one, is refused even where nothing
// runs it any more: a run never sends an attempt twice, so such a command is somebody else's
// (sample_limits.hpp). At most kMaxTrackedEnvs episodes are remembered, the oldest forgotten.

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>

#include "pursuit/services/sample_limits.hpp"

namespace pursuit::services {

class AttemptHistory {
 public:
  // True, and remembered, when `attempt` is later than every attempt of (owner, episode) so far.
  bool Fresh(const std::string& owner, uint64_t episode_id, uint32_t attempt) {
    const auto key = std::make_pair(owner, episode_id);
    auto it = latest_.find(key);
    if (it != latest_.end()) {
      if (attempt <= it->second) return false;
      it->second = attempt;
      return true;
    }
    latest_.emplace(key, attempt);
    order_.push_back(key);
    while (order_.size() > kMaxTrackedEnvs) {
      latest_.erase(order_.front());
      order_.pop_front();
    }
    return true;
  }

 private:
  std::map<std::pair<std::string, uint64_t>, uint32_t> latest_;
  std::deque<std::pair<std::string, uint64_t>> order_;  // in the order first seen
};

}  // namespace pursuit::services
