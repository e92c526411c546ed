#include "pursuit/services/handshake_recovery.hpp"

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

}  // namespace pursuit::services
