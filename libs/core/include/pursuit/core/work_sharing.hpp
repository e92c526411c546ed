#pragma once
// Runs the items of a small batch (a simulator's slots, one step each) on the calling thread and
// on a few helper threads, each item exactly once.
//
// The caller takes items too, and it never waits for a helper that has not started one: a helper
// that is not scheduled in time (every core busy) leaves its share to the caller. So a batch costs
// at most one wake-up more than running it on the caller alone, and with an idle core it takes
// about the time of its slowest item. Items claim their index from one counter that also holds
// the batch's number, so a helper that wakes late for a batch already done claims nothing of the
// next one.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace pursuit::core {

class WorkSharing {
 public:
  // `threads`: the caller and its helpers together (1: the caller alone, no thread is made).
  // `on_helper_start` runs once on each helper before its first item (per-thread set-up such as
  // ODE's thread data).
  explicit WorkSharing(int threads, std::function<void()> on_helper_start = nullptr);
  ~WorkSharing();
  WorkSharing(const WorkSharing&) = delete;
  WorkSharing& operator=(const WorkSharing&) = delete;

  // Calls work(i) for every i in [0, items) and returns once all have returned. `work` must not
  // throw, and items must not depend on one another.
  void Run(size_t items, const std::function<void(size_t)>& work);

  int Threads() const { return static_cast<int>(helpers_.size()) + 1; }

 private:
  void HelperLoop(const std::function<void()>& on_start);
  // Claims the next item of batch `batch`; false when none is left or the batch is over.
  bool Claim(uint32_t batch, uint32_t items, uint32_t& index);
  void Work(uint32_t batch, uint32_t items, const std::function<void(size_t)>* work);

  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;              // guarded by mutex_
  uint32_t batch_ = 0;                 // guarded by mutex_: the batch helpers are woken for
  uint32_t items_ = 0;                 // guarded by mutex_
  const std::function<void(size_t)>* work_ = nullptr;  // guarded by mutex_
  std::atomic<uint64_t> claim_{0};     // batch << 32 | next index
  std::atomic<uint32_t> done_{0};      // items of the current batch finished
  std::vector<std::thread> helpers_;   // last: started once everything they use exists
};

}  // namespace pursuit::core
