#include "pursuit/core/work_sharing.hpp"

namespace pursuit::core {

WorkSharing::WorkSharing(int threads, std::function<void()> on_helper_start) {
  for (int i = 1; i < threads; ++i) {
    helpers_.emplace_back([this, on_helper_start] { HelperLoop(on_helper_start); });
  }
}

WorkSharing::~WorkSharing() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& t : helpers_) t.join();
}

bool WorkSharing::Claim(uint32_t batch, uint32_t items, uint32_t& index) {
  uint64_t c = claim_.load(std::memory_order_acquire);
  while (static_cast<uint32_t>(c >> 32) == batch && static_cast<uint32_t>(c) < items) {
    if (claim_.compare_exchange_weak(c, c + 1, std::memory_order_acq_rel)) {
      index = static_cast<uint32_t>(c);
      return true;
    }
  }
  return false;
}

void WorkSharing::Work(uint32_t batch, uint32_t items, const std::function<void(size_t)>* work) {
  uint32_t index = 0;
  while (Claim(batch, items, index)) {
    (*work)(index);
    done_.fetch_add(1, std::memory_order_acq_rel);
    done_.notify_all();
  }
}

void WorkSharing::Run(size_t items, const std::function<void(size_t)>& work) {
  if (helpers_.empty() || items <= 1) {
    for (size_t i = 0; i < items; ++i) work(i);
    return;
  }
  const auto n = static_cast<uint32_t>(items);
  uint32_t batch = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    batch = ++batch_;
    items_ = n;
    work_ = &work;
    done_.store(0, std::memory_order_relaxed);
    claim_.store(static_cast<uint64_t>(batch) << 32, std::memory_order_release);
  }
  wake_.notify_all();
  Work(batch, n, &work);
  // Only items a helper has claimed are left: it is running them.
  for (uint32_t d = done_.load(std::memory_order_acquire); d < n;
       d = done_.load(std::memory_order_acquire)) {
    done_.wait(d, std::memory_order_acquire);
  }
}

void WorkSharing::HelperLoop(const std::function<void()>& on_start) {
  if (on_start) on_start();
  uint32_t seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return stopping_ || batch_ != seen; });
    if (stopping_) return;
    seen = batch_;
    const uint32_t items = items_;
    const std::function<void(size_t)>* work = work_;
    lock.unlock();
    // work_ is still the batch's: the caller returns only once every claimed item is done, and
    // a claim of another batch than `seen` fails.
    Work(seen, items, work);
    lock.lock();
  }
}

}  // namespace pursuit::core
