#include "pursuit/services/handshake_recovery.hpp"

#include <chrono>

#include "pursuit/core/logging.hpp"

namespace pursuit::services {

namespace {
// Lower ranks give way: the state a re-created participant may cost grows with the rank.
int Rank(const std::string& participant_name) {
  if (participant_name == "pursuit-simulator" || participant_name == "pursuit-perception") return 0;
  if (participant_name == "pursuit-evaluator") return 1;
  if (participant_name == "pursuit-learner") return 2;
  return 3;  // a command: it never re-creates its participant
}
}  // namespace

bool RecreatesForStall(const std::string& my_name, const std::string& my_guid,
                       const transport::StalledHandshake& stall) {
  // Two services of a kind never talk to each other: their handshake can stay open.
  if (my_name == stall.name) return false;
  const int mine = Rank(my_name);
  const int theirs = Rank(stall.name);
  if (mine == 3) return false;
  if (mine != theirs) return mine < theirs;
  return my_guid > stall.guid;
}

HandshakeWatchdog::HandshakeWatchdog(const std::string& program,
                                     const transport::Participant& participant, Service& service,
                                     std::set<std::string>& mended_peers)
    : thread_([this, &program, &participant, &service, &mended_peers] {
        Watch(program, participant, service, mended_peers);
      }) {}

HandshakeWatchdog::~HandshakeWatchdog() { thread_.join(); }

void HandshakeWatchdog::Watch(const std::string& program,
                              const transport::Participant& participant, Service& service,
                              std::set<std::string>& mended_peers) {
  const std::string me = participant.Guid();
  for (int tick = 1; !service.StopRequested(); ++tick) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (tick % 10 != 0) continue;
    for (const auto& stall : participant.StalledHandshakes(kHandshakeStallS)) {
      // Once per peer: a peer that stalls a second participant too is not this bug (it may be
      // frozen), and re-creating ours again would not help.
      if (mended_peers.count(stall.guid) != 0 || !RecreatesForStall(program, me, stall) ||
          !service.Restartable()) {
        continue;
      }
      core::Logger("dds")->warn(
          "no DDS Security handshake with {} ({}) after {:.0f} s (a Fast DDS 2.9 stall); this "
          "service starts again on a new participant",
          stall.name, stall.guid, stall.waited_s);
      mended_peers.insert(stall.guid);
      recreate_ = true;
      service.Stop();
      return;
    }
  }
}

}  // namespace pursuit::services
