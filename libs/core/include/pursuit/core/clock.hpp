#pragma once
// Monotonic time for measurements; wall time only for file names.

#include <chrono>
#include <cstdint>
#include <string>

namespace pursuit::core {

inline double MonotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

inline int64_t MonotonicNanos() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

class Stopwatch {
 public:
  Stopwatch() : start_(MonotonicSeconds()) {}
  double Seconds() const { return MonotonicSeconds() - start_; }
  void Restart() { start_ = MonotonicSeconds(); }

 private:
  double start_;
};

}  // namespace pursuit::core
