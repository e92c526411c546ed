// HandshakeLedger: which credentialed peers' DDS Security handshakes have stayed open too long.
#include "pursuit/transport/handshake_watch.hpp"

#include <gtest/gtest.h>

namespace pursuit::transport {
namespace {

TEST(HandshakeLedger, ACredentialedPeerNotAuthenticatedInTimeIsStalled) {
  HandshakeLedger ledger;
  ledger.Discovered("aa.01", "pursuit-perception", true, 100.0);
  EXPECT_TRUE(ledger.Stalled(107.9, 8.0).empty());
  const auto stalled = ledger.Stalled(108.5, 8.0);
  ASSERT_EQ(stalled.size(), 1u);
  EXPECT_EQ(stalled[0].name, "pursuit-perception");
  EXPECT_EQ(stalled[0].guid, "aa.01");
  EXPECT_DOUBLE_EQ(stalled[0].waited_s, 8.5);
}

TEST(HandshakeLedger, AnEndedAuthenticationIsNotStalledWhicheverWayItEnded) {
  HandshakeLedger ledger;
  ledger.Discovered("aa.01", "pursuit-learner", true, 0.0);
  ledger.Discovered("aa.02", "pursuit-learner", true, 0.0);
  ledger.Decided("aa.01");  // authorized
  ledger.Decided("aa.02");  // or refused: the handshake ended
  EXPECT_TRUE(ledger.Stalled(60.0, 8.0).empty());
}

TEST(HandshakeLedger, AnEndReportedBeforeTheDiscoveryStillCounts) {
  HandshakeLedger ledger;
  ledger.Decided("aa.01");
  ledger.Discovered("aa.01", "pursuit-learner", true, 0.0);
  EXPECT_TRUE(ledger.Stalled(60.0, 8.0).empty());
}

TEST(HandshakeLedger, APeerWithoutCredentialsIsNeverStalled) {
  HandshakeLedger ledger;
  ledger.Discovered("bb.01", "intruder", false, 0.0);
  EXPECT_TRUE(ledger.Stalled(60.0, 8.0).empty());
}

TEST(HandshakeLedger, APeerThatLeftIsForgottenAndTimedAfreshWhenItReturns) {
  HandshakeLedger ledger;
  ledger.Discovered("aa.01", "pursuit-simulator", true, 0.0);
  ledger.Removed("aa.01");
  EXPECT_TRUE(ledger.Stalled(60.0, 8.0).empty());
  ledger.Discovered("aa.01", "pursuit-simulator", true, 55.0);
  EXPECT_TRUE(ledger.Stalled(60.0, 8.0).empty());
  EXPECT_EQ(ledger.Stalled(63.0, 8.0).size(), 1u);
}

TEST(HandshakeLedger, ARepeatedAnnouncementKeepsTheFirstTimeAndTheLongestWaitComesFirst) {
  HandshakeLedger ledger;
  ledger.Discovered("aa.02", "pursuit-learner", true, 5.0);
  ledger.Discovered("aa.01", "pursuit-simulator", true, 0.0);
  ledger.Discovered("aa.01", "pursuit-simulator", true, 9.0);
  const auto stalled = ledger.Stalled(20.0, 8.0);
  ASSERT_EQ(stalled.size(), 2u);
  EXPECT_EQ(stalled[0].guid, "aa.01");
  EXPECT_DOUBLE_EQ(stalled[0].waited_s, 20.0);
  EXPECT_EQ(stalled[1].guid, "aa.02");
}

TEST(HandshakeLedger, PeersListsWhoIsOnTheDomainAndWhoseHandshakeIsOpen) {
  HandshakeLedger ledger;
  EXPECT_TRUE(ledger.Peers().empty());
  ledger.Discovered("aa.03", "pursuit-simulator", false, 0.0);  // no security: no handshakes
  ledger.Discovered("aa.02", "pursuit-learner", true, 0.0);
  ledger.Discovered("aa.01", "pursuit-perception", true, 0.0);
  ledger.Decided("aa.01");
  ledger.Decided("aa.09");  // an authentication whose discovery was not reported yet
  EXPECT_EQ(ledger.Peers(), (std::vector<std::string>{"pursuit-learner (handshake open)",
                                                      "pursuit-perception", "pursuit-simulator"}));
  ledger.Removed("aa.02");
  EXPECT_EQ(ledger.Peers(), (std::vector<std::string>{"pursuit-perception", "pursuit-simulator"}));
}

}  // namespace
}  // namespace pursuit::transport
