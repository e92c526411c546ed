#pragma once
// Under DDS Security (the `secure` profile), two participants authenticate each other by a
// handshake before they exchange anything. Fast DDS 2.9.1 sometimes leaves that handshake
// unfinished for good when the CPU is saturated: both participants discovered each other, neither
// ever authenticates the other, and a fresh participant in either process authenticates at once
// (docs/decisions.md, "Secure handshakes that never end"). The ledger below tells which
// credentialed remote participants have waited longer than they should; Participant keeps one,
// and a service re-creates its participant for such a peer (services/handshake_recovery.hpp).

#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace pursuit::transport {

struct StalledHandshake {
  std::string name;  // the remote participant's name (pursuit-<program>)
  std::string guid;  // its GUID prefix, as Fast DDS prints it
  double waited_s = 0.0;
};

class HandshakeLedger {
 public:
  // A remote participant was discovered (its announcement reached this one). Only a
  // `credentialed` one (it announced an identity token) can authenticate; a participant without
  // credentials is refused by design and never counts as stalled.
  void Discovered(const std::string& guid, const std::string& name, bool credentialed, double now);
  // Its authentication ended, either way (authorized or refused).
  void Decided(const std::string& guid);
  // It left the domain (or its lease expired).
  void Removed(const std::string& guid);
  // Credentialed remote participants discovered at least `older_than_s` before `now` whose
  // authentication has not ended, longest waiting first.
  std::vector<StalledHandshake> Stalled(double now, double older_than_s) const;
  // The remote participants discovered and not lost since, by name in order, a credentialed one
  // whose authentication has not ended marked " (handshake open)".
  std::vector<std::string> Peers() const;

 private:
  struct Remote {
    std::string name;
    double since = 0.0;
    bool credentialed = false;
    bool decided = false;
  };
  mutable std::mutex mutex_;
  std::map<std::string, Remote> remotes_;  // by GUID prefix
};

}  // namespace pursuit::transport
