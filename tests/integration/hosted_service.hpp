#pragma once
// A service hosted in the test's own process: its Run() on a thread for the lifetime of the
// object, stopped and joined at the end (DESIGN.md §3: services are classes so tests can do this).

#include <memory>
#include <thread>

#include "pursuit/services/service.hpp"

namespace pursuit::testing {

class Hosted {
 public:
  explicit Hosted(std::unique_ptr<services::Service> service)
      : service_(std::move(service)), thread_([this] { service_->Run(); }) {}
  ~Hosted() {
    service_->Stop();
    thread_.join();
  }
  Hosted(const Hosted&) = delete;
  Hosted& operator=(const Hosted&) = delete;

 private:
  std::unique_ptr<services::Service> service_;
  std::thread thread_;
};

}  // namespace pursuit::testing
