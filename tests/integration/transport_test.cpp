// The transport wrappers over real Fast DDS: typed publish/subscribe between two participants,
// and request/reply with correlation ids and timeouts.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "pursuit/msg/evalPubSubTypes.h"
#include "pursuit/msg/statusPubSubTypes.h"
#include "pursuit/transport/request_reply.hpp"
#include "test_support.hpp"

namespace pursuit::transport {
namespace {

using testing::WaitUntil;

constexpr double kDiscoveryS = 30.0;  // bounds only a failure

TEST(Transport, SamplesCrossParticipants) {
  Participant a({161, "a"});
  Participant b({161, "b"});
  std::atomic<int> got{0};
  std::string last_id;
  Reader<msg::ServiceStatusPubSubType> reader(b, "test/status", Purpose::kControl,
                                              [&](msg::ServiceStatus&& s) {
                                                last_id = s.service_id();
                                                ++got;
                                              });
  Writer<msg::ServiceStatusPubSubType> writer(a, "test/status", Purpose::kControl);
  ASSERT_TRUE(WaitUntil([&] { return writer.MatchedReaders() == 1; }, kDiscoveryS));
  msg::ServiceStatus s;
  s.service_id("x-1");
  ASSERT_TRUE(writer.Write(s));
  ASSERT_TRUE(WaitUntil([&] { return got.load() == 1; }, kDiscoveryS));
  EXPECT_EQ(last_id, "x-1");
}

TEST(Transport, LatchedSamplesReachLateJoiners) {
  Participant a({162, "a"});
  Writer<msg::ServiceStatusPubSubType> writer(a, "test/latched", Purpose::kLatched);
  msg::ServiceStatus s;
  s.service_id("early");
  writer.Write(s);
  Participant b({162, "b"});
  std::atomic<int> got{0};
  Reader<msg::ServiceStatusPubSubType> reader(b, "test/latched", Purpose::kLatched,
                                              [&](msg::ServiceStatus&&) { ++got; });
  EXPECT_TRUE(WaitUntil([&] { return got.load() == 1; }, kDiscoveryS));
}

// What the runner and the simulators act on when a perception is made again (fault_test.cpp):
// a reader knows which writers of its samples are still matched, and a writer counts every
// reader that matched it, a returning one too.
TEST(Transport, AReaderKnowsWhichWritersAreMatchedAndAWriterCountsItsMatches) {
  Participant a({157, "a"});
  Participant b({157, "b"});
  std::atomic<WriterId> from{0};
  Reader<msg::ServiceStatusPubSubType> reader(
      b, "test/matched", Purpose::kBatch,
      [&](std::vector<msg::ServiceStatus>&&, std::vector<WriterId>&& writers) {
        from = writers.back();
      });
  auto writer = std::make_unique<Writer<msg::ServiceStatusPubSubType>>(a, "test/matched",
                                                                       Purpose::kBatch);
  ASSERT_TRUE(WaitUntil([&] { return writer->MatchedReaders() == 1; }, kDiscoveryS));
  EXPECT_EQ(writer->Matches(), 1u);
  ASSERT_TRUE(WaitUntil([&] { return reader.MatchedWriters() == 1; }, kDiscoveryS));
  ASSERT_TRUE(writer->Write(msg::ServiceStatus{}));
  ASSERT_TRUE(WaitUntil([&] { return from.load() != 0; }, kDiscoveryS));
  EXPECT_TRUE(reader.Matched(from.load()));
  EXPECT_FALSE(reader.Matched(from.load() + 1));
  EXPECT_EQ(reader.Unmatches(), 0u);
  {
    Reader<msg::ServiceStatusPubSubType> second(
        b, "test/matched", Purpose::kBatch,
        [](std::vector<msg::ServiceStatus>&&, std::vector<WriterId>&&) {});
    ASSERT_TRUE(WaitUntil([&] { return writer->MatchedReaders() == 2; }, kDiscoveryS));
  }
  ASSERT_TRUE(WaitUntil([&] { return writer->MatchedReaders() == 1; }, kDiscoveryS));
  EXPECT_EQ(writer->Matches(), 2u);  // the second reader's match, not undone by its leaving
  writer.reset();
  ASSERT_TRUE(WaitUntil([&] { return !reader.Matched(from.load()); }, kDiscoveryS));
  EXPECT_EQ(reader.Unmatches(), 1u);
}

using EvalRequester = Requester<msg::EvalRequestPubSubType, msg::EvalReportPubSubType>;
using EvalReplier = Replier<msg::EvalRequestPubSubType, msg::EvalReportPubSubType>;

TEST(Transport, RepliesReachOnlyTheirRequester) {
  Participant server({163, "server"});
  Participant client({163, "client"});
  EvalReplier replier(server, "test/eval", [](const msg::EvalRequest& r) {
    msg::EvalReport rep;
    rep.result_json(r.policy() + ":" + std::to_string(r.episodes()));
    return rep;
  });
  EvalRequester alice(client, "test/eval", "alice");
  EvalRequester bob(client, "test/eval", "bob");
  ASSERT_TRUE(alice.WaitForService(std::chrono::seconds(static_cast<int>(kDiscoveryS))));
  ASSERT_TRUE(bob.WaitForService(std::chrono::seconds(static_cast<int>(kDiscoveryS))));
  // Both reply readers matched on the replier's side too (one failed run under load lacked it).
  WaitUntil([&] { return replier.MatchedRequesters() >= 2; }, kDiscoveryS);
  ASSERT_EQ(replier.MatchedRequesters(), 2);
  msg::EvalRequest ra;
  ra.policy("tpm");
  ra.episodes(3);
  msg::EvalRequest rb = ra;
  rb.policy("proportional");
  std::optional<msg::EvalReport> got_b;
  std::thread tb([&] { got_b = bob.Call(rb, std::chrono::seconds(5)); });
  const auto got_a = alice.Call(ra, std::chrono::seconds(5));
  tb.join();
  ASSERT_TRUE(got_a.has_value());
  ASSERT_TRUE(got_b.has_value());
  EXPECT_EQ(got_a->result_json(), "tpm:3");
  EXPECT_EQ(got_a->client_id(), "alice");
  EXPECT_EQ(got_b->result_json(), "proportional:3");
}

TEST(Transport, CallTimesOutWithoutAReplier) {
  Participant client({164, "client"});
  EvalRequester requester(client, "test/nobody", "c");
  EXPECT_FALSE(requester.WaitForService(std::chrono::milliseconds(300)));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(requester.Call(msg::EvalRequest{}, std::chrono::milliseconds(300)).has_value());
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(290));
}

TEST(Transport, DomainOutOfRangeIsAClearError) {
  EXPECT_THROW(Participant({400, "x"}), std::invalid_argument);
}

}  // namespace
}  // namespace pursuit::transport
