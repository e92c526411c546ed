#pragma once
// Keeps the last N latency samples (microseconds) and answers percentiles, for the status
// counters that `pursuit status` and the pipeline benchmark read.

#include <algorithm>
#include <mutex>
#include <vector>

namespace pursuit::services {

class LatencyRecorder {
 public:
  explicit LatencyRecorder(size_t capacity = 20000) : capacity_(capacity) {}
  void Add(double micros) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (samples_.size() < capacity_) {
      samples_.push_back(micros);
    } else {
      samples_[next_] = micros;
    }
    next_ = (next_ + 1) % capacity_;
  }
  // p in [0, 1]; 0 when empty.
  double Percentile(double p) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (samples_.empty()) return 0.0;
    std::vector<double> sorted = samples_;
    const auto k = static_cast<size_t>(p * static_cast<double>(sorted.size() - 1) + 0.5);
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<ptrdiff_t>(k), sorted.end());
    return sorted[k];
  }

 private:
  mutable std::mutex mutex_;
  size_t capacity_;
  size_t next_ = 0;
  std::vector<double> samples_;
};

}  // namespace pursuit::services
