#pragma once
// Which transitions a learner has received, to count a second copy instead of learning from it
// twice. Keyed by (episode, attempt, step). A set of every key grew without bound (a PPO run of
// 1.1 M steps kept about 70 MB of tuples); this keeps one bit per step of each episode attempt
// and forgets the oldest episodes (the smallest ids: a run hands out ids in order) beyond
// `max_episodes`, whose copies cannot come any more: the coordinator publishes an episode's
// transitions within the episode's lifetime.

#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace pursuit::coord {

class TransitionLedger {
 public:
  explicit TransitionLedger(std::size_t max_episodes = 8192) : max_episodes_(max_episodes) {}

  // True the first time a key is seen; false for a copy (and counts it).
  bool FirstTime(uint64_t episode_id, uint32_t attempt, uint32_t step);
  void Clear() { steps_.clear(); }
  std::size_t Episodes() const { return steps_.size(); }
  uint64_t Copies() const { return copies_; }

 private:
  std::size_t max_episodes_;
  std::map<std::pair<uint64_t, uint32_t>, std::vector<bool>> steps_;
  uint64_t copies_ = 0;
};

}  // namespace pursuit::coord
