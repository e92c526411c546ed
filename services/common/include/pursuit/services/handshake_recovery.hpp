#pragma once
// What a service does about a DDS Security handshake that never ends (transport/
// handshake_watch.hpp): Fast DDS 2.9.1 can leave a pair of participants unauthenticated for good,
// and re-creating either participant starts a fresh handshake, which completes. Both sides see
// the stall; exactly one of them re-creates its participant (RunServiceMain), and only where that
// loses nothing that cannot be redone: a simulator's or perception's attempts in flight are re-run
// by their runners, but a learner that has learned or an evaluator answering a request keeps its
// participant.

#include <atomic>
#include <set>
#include <string>
#include <thread>

#include "pursuit/services/service.hpp"
#include "pursuit/transport/handshake_watch.hpp"
#include "pursuit/transport/participant.hpp"

namespace pursuit::services {

// A handshake still open this long after discovery is stalled: they take 0.1-2 s here, 3 s on a
// saturated CPU, and Fast DDS repeats a lost handshake message every second.
inline constexpr double kHandshakeStallS = 8.0;

// Whether the participant named `my_name` (pursuit-<program>), whose GUID prefix is `my_guid`,
// is the side of `stall` that re-creates its participant. Of two services, the one that holds
// less state does (simulator and perception, then evaluator, then learner), and of a simulator
// and a perception the one whose GUID is greater; two services of one kind never talk, and
// neither does. A command (pursuit train, eval, status, ...) never re-creates its participant, so
// a service stalled with one re-creates its own.
bool RecreatesForStall(const std::string& my_name, const std::string& my_guid,
                       const transport::StalledHandshake& stall);

// Watches `participant`'s handshakes while `service` runs (RunServiceMain): on a stall that this
// side should mend, with a peer not mended for before (`mended_peers`, GUIDs, kept across
// re-creations), it logs why, stops the service and reports Recreate(). Looks twice a second and
// ends within 50 ms of the service's stop.
class HandshakeWatchdog {
 public:
  HandshakeWatchdog(const std::string& program, const transport::Participant& participant,
                    Service& service, std::set<std::string>& mended_peers);
  ~HandshakeWatchdog();
  HandshakeWatchdog(const HandshakeWatchdog&) = delete;
  HandshakeWatchdog& operator=(const HandshakeWatchdog&) = delete;
  bool Recreate() const { return recreate_; }

 private:
  void Watch(const std::string& program, const transport::Participant& participant,
             Service& service, std::set<std::string>& mended_peers);
  std::atomic<bool> recreate_{false};
  std::thread thread_;
};

}  // namespace pursuit::services
