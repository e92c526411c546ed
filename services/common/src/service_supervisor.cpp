#include "pursuit/services/service_supervisor.hpp"

#include <chrono>
#include <filesystem>

#include "pursuit/core/logging.hpp"

namespace pursuit::services {

ServiceSupervisor::ServiceSupervisor(std::vector<ServiceCommand> commands, bool restart)
    : restart_(restart) {
  for (auto& c : commands) {
    std::filesystem::create_directories(std::filesystem::path(c.log_file).parent_path());
    Entry e;
    e.process = std::make_unique<ChildProcess>(c.argv, c.log_file);
    e.command = std::move(c);
    entries_.push_back(std::move(e));
  }
  watcher_ = std::thread([this] { Watch(); });
}

ServiceSupervisor::~ServiceSupervisor() { StopAll(); }

void ServiceSupervisor::StopAll() {
  stop_ = true;
  if (watcher_.joinable()) watcher_.join();
  std::vector<ChildProcess*> running;
  for (auto& e : entries_) {
    if (e.process) running.push_back(e.process.get());
  }
  services::StopAll(std::move(running));
}

std::vector<std::string> ServiceSupervisor::Restarts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return restarts_;
}

void ServiceSupervisor::Watch() {
  auto log = core::Logger("supervisor");
  while (!stop_) {
    for (auto& e : entries_) {
      if (stop_ || e.given_up || e.process->Running()) continue;
      const int status = e.process->Stop(0.0);  // reaps it; the exit status (or -signal)
      if (!restart_) {
        log->warn("{} exited (status {}); not restarted (pursuit train --restart-failed does)",
                  e.command.name, status);
        e.given_up = true;
        continue;
      }
      if (e.restarts >= kMaxRestartsPerService) {
        log->error("{} exited (status {}) after {} restarts; giving up on it", e.command.name,
                   status, e.restarts);
        e.given_up = true;
        continue;
      }
      ++e.restarts;
      log->warn("{} exited (status {}); restarting it ({} of at most {})", e.command.name, status,
                e.restarts, kMaxRestartsPerService);
      e.process = std::make_unique<ChildProcess>(e.command.argv, e.command.log_file);
      std::lock_guard<std::mutex> lock(mutex_);
      restarts_.push_back(e.command.name + " (exit " + std::to_string(status) + ")");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

}  // namespace pursuit::services
