// RecreatesForStall: of the two sides of a stalled DDS Security handshake, exactly one service
// re-creates its participant, the one holding less state; a command never does.
#include "pursuit/services/handshake_recovery.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace pursuit::services {
namespace {

// Whether `a` (named, with GUID) re-creates for a stall with `b`, and `b` for one with `a`.
std::pair<bool, bool> Sides(const std::string& a, const std::string& a_guid, const std::string& b,
                            const std::string& b_guid) {
  return {RecreatesForStall(a, a_guid, {b, b_guid, 9.0}),
          RecreatesForStall(b, b_guid, {a, a_guid, 9.0})};
}

TEST(HandshakeRecovery, TheServiceHoldingLessStateGivesWay) {
  EXPECT_EQ(Sides("pursuit-perception", "aa", "pursuit-learner", "bb"),
            std::make_pair(true, false));
  EXPECT_EQ(Sides("pursuit-simulator", "ff", "pursuit-evaluator", "00"),
            std::make_pair(true, false));
  EXPECT_EQ(Sides("pursuit-evaluator", "ff", "pursuit-learner", "00"),
            std::make_pair(true, false));
}

TEST(HandshakeRecovery, OfASimulatorAndAPerceptionTheGreaterGuidGivesWay) {
  EXPECT_EQ(Sides("pursuit-simulator", "df.02", "pursuit-perception", "df.01"),
            std::make_pair(true, false));
  EXPECT_EQ(Sides("pursuit-simulator", "c1.e5", "pursuit-perception", "df.31"),
            std::make_pair(false, true));
}

TEST(HandshakeRecovery, TwoServicesOfAKindNeverTalkAndNeitherGivesWay) {
  for (const std::string kind :
       {"pursuit-simulator", "pursuit-perception", "pursuit-evaluator", "pursuit-learner"}) {
    EXPECT_EQ(Sides(kind, "c1.01", kind, "c1.02"), std::make_pair(false, false)) << kind;
  }
}

TEST(HandshakeRecovery, ACommandNeverRecreatesAndItsServicePeerDoes) {
  for (const std::string command : {"pursuit-coordinator", "pursuit-eval", "pursuit-status",
                                    "someone-else"}) {
    for (const std::string service :
         {"pursuit-simulator", "pursuit-perception", "pursuit-evaluator", "pursuit-learner"}) {
      EXPECT_EQ(Sides(command, "00", service, "ff"), std::make_pair(false, true))
          << command << " / " << service;
    }
    EXPECT_EQ(Sides(command, "00", "pursuit-eval", "ff"), std::make_pair(false, false));
  }
}

}  // namespace
}  // namespace pursuit::services
