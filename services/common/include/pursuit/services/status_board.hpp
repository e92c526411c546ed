#pragma once
// Service discovery and health. Every service publishes a ServiceStatus heartbeat (volatile, with
// deadline and liveliness QoS) every kHeartbeatPeriodS; a PeerDirectory keeps the latest status
// of each peer, drops peers that fell silent for longer than the liveliness lease, and refuses
// peers whose schema hash differs from ours with one clear error per peer.

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "pursuit/msg/statusPubSubTypes.h"
#include "pursuit/transport/reader.hpp"
#include "pursuit/transport/writer.hpp"

namespace pursuit::services {

using Counters = std::vector<std::pair<std::string, double>>;

struct ServiceIdentity {
  std::string service_id;  // unique on the domain, e.g. simulator-host-1234
  std::string kind;        // simulator, perception, learner, evaluator, coordinator
  uint32_t slots = 0;
};

// The schema hash this process announces: the build's, unless PURSUIT_SCHEMA_HASH_OVERRIDE is set
// (used by the schema-mismatch test to impersonate a peer built from other IDL).
std::string AnnouncedSchemaHash();
std::string HostName();
// "<kind>-<host>-<pid>" (plus a suffix when one process hosts several services).
std::string MakeServiceId(const std::string& kind, const std::string& suffix = "");

class StatusPublisher {
 public:
  StatusPublisher(transport::Participant& participant, ServiceIdentity identity,
                  std::function<Counters()> counters);
  ~StatusPublisher();
  StatusPublisher(const StatusPublisher&) = delete;
  StatusPublisher& operator=(const StatusPublisher&) = delete;
  void PublishNow(const std::string& state);

 private:
  void Loop();
  ServiceIdentity identity_;
  std::function<Counters()> counters_;
  transport::Writer<msg::ServiceStatusPubSubType> writer_;
  double started_s_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// A peer silent for this long is gone: 6 heartbeats (every kHeartbeatPeriodS) missed. A peer
// dropped by mistake (a stall under load) costs a re-run of its episodes and comes back with its
// next heartbeat.
inline constexpr double kPeerSilenceS = 1.5;

struct PeerInfo {
  msg::ServiceStatus status;
  double last_seen_s = 0.0;
  bool schema_ok = true;
};

class PeerDirectory {
 public:
  explicit PeerDirectory(transport::Participant& participant);

  // Live peers of `kind` with a matching schema ("" = every kind).
  std::vector<msg::ServiceStatus> Live(const std::string& kind = "") const;
  // Every peer heard from recently, including refused ones (for `pursuit status`).
  std::vector<PeerInfo> All() const;
  // Peers whose schema hash differs from ours, and announcements not listed for lack of room.
  size_t Refused() const;
  // The participants DDS discovered, heartbeat or not (transport::Participant::DiscoveredPeers).
  std::vector<std::string> DiscoveredParticipants() const {
    return participant_.DiscoveredPeers();
  }

  // At most this many peers are listed; one silent for kForgetPeerS makes room for a new one.
  static constexpr size_t kMaxPeers = 1024;
  static constexpr double kForgetPeerS = 10.0 * kPeerSilenceS;

 private:
  void OnStatus(msg::ServiceStatus&& status);
  const transport::Participant& participant_;
  mutable std::mutex mutex_;
  std::map<std::string, PeerInfo> peers_;
  uint64_t unlisted_ = 0;
  uint64_t mismatches_ = 0;  // peers refused for their schema, for the log
  std::string our_hash_;
  transport::Reader<msg::ServiceStatusPubSubType> reader_;
};

double CounterValue(const msg::ServiceStatus& status, const std::string& name, double fallback);

}  // namespace pursuit::services
