#include "pursuit/transport/handshake_watch.hpp"

#include <algorithm>

namespace pursuit::transport {

void HandshakeLedger::Discovered(const std::string& guid, const std::string& name,
                                 bool credentialed, double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  // A second announcement of a known participant keeps its first time.
  remotes_.try_emplace(guid, Remote{name, now, credentialed, false});
}

void HandshakeLedger::Decided(const std::string& guid) {
  std::lock_guard<std::mutex> lock(mutex_);
  // The authentication's end can be reported before the discovery: it is kept as decided.
  remotes_[guid].decided = true;
}

void HandshakeLedger::Removed(const std::string& guid) {
  std::lock_guard<std::mutex> lock(mutex_);
  remotes_.erase(guid);
}

std::vector<StalledHandshake> HandshakeLedger::Stalled(double now, double older_than_s) const {
  std::vector<StalledHandshake> stalled;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [guid, r] : remotes_) {
      if (r.credentialed && !r.decided && now - r.since >= older_than_s) {
        stalled.push_back({r.name, guid, now - r.since});
      }
    }
  }
  std::sort(stalled.begin(), stalled.end(),
            [](const auto& a, const auto& b) { return a.waited_s > b.waited_s; });
  return stalled;
}

std::vector<std::string> HandshakeLedger::Peers() const {
  std::vector<std::string> peers;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [guid, r] : remotes_) {
      if (r.name.empty()) continue;  // an authentication reported, its discovery not yet
      peers.push_back(r.name + (r.credentialed && !r.decided ? " (handshake open)" : ""));
    }
  }
  std::sort(peers.begin(), peers.end());
  return peers;
}

}  // namespace pursuit::transport
