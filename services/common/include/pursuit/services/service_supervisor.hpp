#pragma once
// The local services of `pursuit train` (embedded mode), watched. With restarting on
// (--restart-failed), a service that exits while the run is on (killed, crashed) is started again
// with the same command line, its log appended to the same file; a service that keeps dying is
// given up after kMaxRestartsPerService. The coordinator notices the gap through the heartbeats:
// a simulator's episodes run elsewhere, and a learner's loss continues the run from its newest
// checkpoint (coordinator.hpp, LearnerLost).

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "pursuit/services/child_process.hpp"

namespace pursuit::services {

class ServiceSupervisor {
 public:
  static constexpr int kMaxRestartsPerService = 5;

  ServiceSupervisor(std::vector<ServiceCommand> commands, bool restart);
  ~ServiceSupervisor();  // stops watching, then stops every service (SIGTERM, then SIGKILL)
  ServiceSupervisor(const ServiceSupervisor&) = delete;
  ServiceSupervisor& operator=(const ServiceSupervisor&) = delete;

  size_t Size() const { return entries_.size(); }
  // Restarts so far, as "<name> (exit <status>)" in order.
  std::vector<std::string> Restarts() const;
  void StopAll();

 private:
  struct Entry {
    ServiceCommand command;
    std::unique_ptr<ChildProcess> process;
    int restarts = 0;
    bool given_up = false;
  };
  void Watch();

  std::vector<Entry> entries_;
  const bool restart_;
  mutable std::mutex mutex_;
  std::vector<std::string> restarts_;
  std::atomic<bool> stop_{false};
  std::thread watcher_;
};

}  // namespace pursuit::services
