#pragma once
// The service processes a pipeline benchmark runs against, started on a private domain, with
// this process's participant on it once every simulator and the other kinds asked for are live.

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "pursuit/services/child_process.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/status_board.hpp"

namespace pursuit::bench {

struct LocalPipeline {
  LocalPipeline(const services::LocalServices& what, int domain, const std::string& logs,
                const std::string& name, const std::vector<std::string>& kinds)
      : children(services::StartLocalServices(what, domain, logs, "warn")),
        participant({domain, name}),
        peers(participant) {
    services::WaitForServices(peers, kinds, 30.0);
    while (static_cast<int>(peers.Live("simulator").size()) < what.simulators) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ~LocalPipeline() {
    for (auto& c : children) c.Stop();
  }

  std::vector<services::ChildProcess> children;
  transport::Participant participant;
  services::PeerDirectory peers;
};

}  // namespace pursuit::bench
