#pragma once
// A service is a class with Run() (blocks until Stop()) over a transport participant, so that a
// test can host several in one process and a main() stays a page.

#include <atomic>
#include <chrono>
#include <thread>

namespace pursuit::services {

class Service {
 public:
  virtual ~Service() = default;
  virtual void Run() = 0;
  // Whether the service can be stopped and made again, on a new participant, without losing
  // what cannot be redone (handshake_recovery.hpp); a service with state it alone holds says no
  // once it has some.
  virtual bool Restartable() const { return true; }
  void Stop() { stop_requested_ = true; }
  bool StopRequested() const { return stop_requested_; }
  const std::atomic<bool>& StopFlag() const { return stop_requested_; }

 protected:
  // For services whose work runs in DDS callbacks: Run() only waits for Stop().
  void WaitForStop() const {
    while (!stop_requested_) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }

 private:
  std::atomic<bool> stop_requested_{false};
};

}  // namespace pursuit::services
