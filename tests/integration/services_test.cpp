// Services hosted in one process, talking real DDS on private domains; and service processes
// started from their binaries. Bad input at the service level: NaN, infinite or wrongly sized
// actions, oversize or malformed frames, and peers built from another schema.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <thread>

#include "pursuit/core/clock.hpp"
#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/services/child_process.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/episode_runner.hpp"
#include "pursuit/services/learner_service.hpp"
#include "pursuit/services/perception_service.hpp"
#include "pursuit/services/simulator_service.hpp"
#include "pursuit/services/topics.hpp"
#include "pursuit/transport/routed_writers.hpp"
#include "hosted_service.hpp"
#include "test_support.hpp"

namespace pursuit::services {
namespace {

using testing::Bin;

using testing::Hosted;

// Answers observations addressed to "bad-actor" with a fixed, invalid action.
class BadActor {
 public:
  BadActor(transport::Participant& p, std::vector<float> values)
      : values_(std::move(values)),
        writers_(p, topics::kActionBatchPrefix),
        reader_(p, topics::ObservationTopic("bad-actor"), transport::Purpose::kRouted,
                [this](msg::ObservationBatch&& b) {
                  msg::ActionBatch answer;
                  answer.simulator_id(b.simulator_id());
                  for (const auto& o : b.rows()) {
                    if (o.terminal()) continue;
                    msg::ActionRow& a = answer.rows().emplace_back();
                    a.env_id(o.env_id());
                    a.episode_id(o.episode_id());
                    a.attempt(o.attempt());
                    a.step(o.step());
                    a.values(values_);
                  }
                  if (!answer.rows().empty()) writers_.Write(b.simulator_id(), answer);
                }) {}

 private:
  std::vector<float> values_;
  transport::RoutedWriters<msg::ActionBatchPubSubType> writers_;
  transport::Reader<msg::ObservationBatchPubSubType> reader_;
};

// The waits below are generous because they only bound a failure: under the sanitizers, beside
// other tests, heartbeats and service start-up can take seconds.
constexpr double kPatienceS = 60.0;

double WaitForCounter(const PeerDirectory& peers, const std::string& kind,
                      const std::string& counter, double at_least) {
  const double until = core::MonotonicSeconds() + kPatienceS;
  double value = -1.0;
  while (core::MonotonicSeconds() < until) {
    for (const auto& s : peers.Live(kind)) value = CounterValue(s, counter, -1.0);
    if (value >= at_least) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return value;
}

coord::EpisodeSpec ShortEpisode(uint64_t id) {
  return {id, 1000 + id, "head/static", "episode_s: 1.0", "tpm"};
}

std::vector<coord::CompletedEpisode> RunEpisodes(transport::Participant& p,
                                                 const PeerDirectory& peers,
                                                 const std::string& actor,
                                                 std::vector<coord::EpisodeSpec> specs) {
  EpisodeRunner runner(p, peers, RunnerOptions{actor, 5.0, 20.0});
  std::vector<coord::CompletedEpisode> done;
  const std::atomic<bool> stop{false};
  runner.Run(specs, [&](coord::CompletedEpisode&& e) { done.push_back(std::move(e)); }, stop);
  return done;
}

TEST(Services, InvalidActionsAreRejectedCountedAndTheSimulatorKeepsRunning) {
  transport::Participant p({151, "services-test"});
  PeerDirectory peers(p);
  Hosted sim(std::make_unique<SimulatorService>(p, SimulatorOptions{"sim-test", 1}));
  Hosted perception(std::make_unique<PerceptionService>(p, PerceptionOptions{}));
  WaitForServices(peers, {"simulator", "perception"}, 10.0);

  for (const auto& [values, expected] :
       std::vector<std::pair<std::vector<float>, std::string>>{
           {{std::nanf("")}, "NaN/inf"},
           {{INFINITY}, "NaN/inf"},
           {{0.1F, 0.2F}, "got 2"}}) {
    BadActor bad(p, values);
    const auto done = RunEpisodes(p, peers, "bad-actor", {ShortEpisode(1)});
    ASSERT_EQ(done.size(), 1U);
    EXPECT_TRUE(done[0].failed);
    EXPECT_NE(done[0].failure.find(expected), std::string::npos) << done[0].failure;
    EXPECT_TRUE(done[0].transitions.empty());  // nothing of a failed episode is committed
  }
  EXPECT_EQ(WaitForCounter(peers, "simulator", "rejected_actions", 3), 3);

  // The same simulator then runs a normal episode to the end.
  Hosted learner(std::make_unique<LearnerService>(p, LearnerOptions{}));
  WaitForServices(peers, {"learner"}, 10.0);
  const auto done = RunEpisodes(p, peers, topics::kLearnerActor, {ShortEpisode(2)});
  ASSERT_EQ(done.size(), 1U);
  EXPECT_FALSE(done[0].failed);
  EXPECT_EQ(done[0].transitions.size(), 15U);  // 1 s at 15 Hz
}

TEST(Services, OversizeAndMalformedFramesAreRefusedAndEndTheirEpisodeWithTheReason) {
  transport::Participant p({152, "frames-test"});
  PeerDirectory peers(p);
  Hosted perception(std::make_unique<PerceptionService>(p, PerceptionOptions{}));
  std::mutex mutex;
  std::map<uint32_t, msg::ObservationRow> rows;  // by env id
  transport::Reader<msg::ObservationBatchPubSubType> obs(
      p, topics::ObservationTopic("frames-test"), transport::Purpose::kRouted,
      [&](msg::ObservationBatch&& b) {
        std::lock_guard<std::mutex> lock(mutex);
        for (auto& r : b.rows()) rows[r.env_id()] = std::move(r);
      });
  transport::Writer<msg::SensorBatchPubSubType> frames(p, topics::kSensorBatch,
                                                       transport::Purpose::kBatch);
  WaitForServices(peers, {"perception"}, 10.0);
  while (frames.MatchedReaders() < 1) std::this_thread::sleep_for(std::chrono::milliseconds(10));

  msg::SensorBatch batch;
  batch.simulator_id("sim-frames-test");
  msg::SensorRow oversize;
  oversize.env_id(1);
  oversize.actor("frames-test");
  oversize.robot("head");
  oversize.has_frame(true);
  oversize.encoding("mono8");
  oversize.width(5000);
  oversize.height(2);
  oversize.data(std::vector<uint8_t>(10000, 0));
  oversize.proprioception({0.0, 0.0});
  msg::SensorRow short_data = oversize;
  short_data.env_id(2);
  short_data.width(160);
  short_data.height(120);
  short_data.data(std::vector<uint8_t>(100, 0));
  msg::SensorRow wrong_encoding = short_data;
  wrong_encoding.env_id(3);
  wrong_encoding.encoding("rgb8");
  wrong_encoding.data(std::vector<uint8_t>(160 * 120, 0));
  msg::SensorRow no_robot = wrong_encoding;
  no_robot.env_id(4);
  no_robot.encoding("mono8");
  no_robot.robot("");
  msg::SensorRow unknown_robot = no_robot;
  unknown_robot.env_id(5);
  unknown_robot.robot("submarine");
  // A well-formed frame in the same batch still gets its observation.
  msg::SensorRow good = unknown_robot;
  good.env_id(6);
  good.robot("head");
  batch.rows({oversize, short_data, wrong_encoding, no_robot, unknown_robot, good});
  frames.Write(batch);

  EXPECT_EQ(WaitForCounter(peers, "perception", "refused_frames", 5), 5);
  testing::WaitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return rows.size() == 6;
      },
      kPatienceS);
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(rows.size(), 6U);
  const std::map<uint32_t, std::string> reasons{{1, "out of range"},
                                                {2, "expected 19200"},
                                                {3, "accepted: mono8, bgr8"},
                                                {4, "robot '' is not known"},
                                                {5, "robot 'submarine' is not known"}};
  for (const auto& [env, reason] : reasons) {
    const msg::ObservationRow& r = rows.at(env);
    EXPECT_FALSE(r.has_features()) << env;
    EXPECT_TRUE(r.terminal()) << env;
    EXPECT_EQ(r.result().status(), kPerceptionRefused) << env;
    EXPECT_NE(r.result().status_detail().find(reason), std::string::npos)
        << env << ": " << r.result().status_detail();
  }
  EXPECT_TRUE(rows.at(6).has_features());
  EXPECT_EQ(rows.at(6).result().status(), 0U);
  EXPECT_FALSE(rows.at(6).features().empty());
}

TEST(Services, PeersWithAnotherSchemaAreRefused) {
  const std::string log = testing::FreshDir("schema") + ".log";
  ::setenv("PURSUIT_SCHEMA_HASH_OVERRIDE", "0123456789abcdef", 1);
  ChildProcess impostor({Bin("pursuit-simulator"), "--domain", "153", "--slots", "1"}, log);
  ::unsetenv("PURSUIT_SCHEMA_HASH_OVERRIDE");

  transport::Participant p({153, "schema-test"});
  PeerDirectory peers(p);
  // The impostor is refused as soon as it is discovered; wait for that, not for a fixed time.
  testing::WaitUntil([&] { return peers.Refused() > 0; }, kPatienceS);
  try {
    WaitForServices(peers, {"simulator"}, 1.0);
    FAIL() << "a simulator with another schema was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("mismatched message schema"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(peers.Refused(), 1U);
  const auto status = testing::StatusUntil(
      "153", "",
      [](const std::string& out) { return out.find("SCHEMA MISMATCH") != std::string::npos; },
      kPatienceS);
  EXPECT_EQ(status.exit_code, 0);
  EXPECT_NE(status.output.find("SCHEMA MISMATCH (hash 0123456789abcdef)"), std::string::npos)
      << status.output;
}

TEST(Services, StatusListsLiveServiceProcesses) {
  const std::string dir = testing::FreshDir("status");
  std::filesystem::create_directories(dir);
  ChildProcess sim({Bin("pursuit-simulator"), "--domain", "154", "--slots", "3"},
                   dir + "/sim.log");
  ChildProcess learner({Bin("pursuit-learner"), "--domain", "154"}, dir + "/learner.log");
  const auto r = testing::StatusUntil(
      "154", "--json",
      [](const std::string& out) {
        return out.find("\"learner\"") != std::string::npos &&
               out.find("\"simulator\"") != std::string::npos;
      },
      kPatienceS);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto json = nlohmann::json::parse(r.output.substr(r.output.find('[')));
  std::map<std::string, nlohmann::json> by_kind;
  for (const auto& s : json) by_kind[s["kind"]] = s;
  ASSERT_EQ(by_kind.count("simulator"), 1U) << r.output;
  ASSERT_EQ(by_kind.count("learner"), 1U) << r.output;
  EXPECT_EQ(by_kind["simulator"]["slots"], 3);
  EXPECT_EQ(by_kind["simulator"]["pid"], sim.Pid());
  EXPECT_TRUE(by_kind["simulator"]["counters"].contains("latency_p99_us"));
  EXPECT_TRUE(by_kind["learner"]["schema_ok"]);
}

// An experiment's learner hosts its training behaviour, and its status lists the counters of
// the learners it hosts only: none of PPO's for a TPM run, none of WFNN's for a PPO run.
TEST(Services, ALearnersStatusListsTheCountersOfWhatItHosts) {
  const std::string dir = testing::FreshDir("learner-counters");
  std::filesystem::create_directories(dir);
  const std::string experiments = testing::SourceDir() + "/deploy/experiments/";
  ChildProcess tpm({Bin("pursuit-learner"), "--domain", "155", "--id", "learner-tpm",
                    "--experiment", experiments + "head-tpm.yaml"},
                   dir + "/tpm.log");
  ChildProcess ppo({Bin("pursuit-learner"), "--domain", "155", "--id", "learner-ppo",
                    "--experiment", experiments + "snake-direct.yaml"},
                   dir + "/ppo.log");
  const auto r = testing::StatusUntil(
      "155", "--json",
      [](const std::string& out) {
        return out.find("learner-tpm") != std::string::npos &&
               out.find("learner-ppo") != std::string::npos;
      },
      kPatienceS);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::map<std::string, nlohmann::json> counters;
  for (const auto& s : nlohmann::json::parse(r.output.substr(r.output.find('[')))) {
    counters[s["service_id"]] = s["counters"];
  }
  ASSERT_EQ(counters.size(), 2U) << r.output;
  EXPECT_TRUE(counters["learner-tpm"].contains("transitions_received")) << r.output;
  EXPECT_FALSE(counters["learner-tpm"].contains("ppo_iterations")) << r.output;
  EXPECT_FALSE(counters["learner-tpm"].contains("replay_size")) << r.output;
  EXPECT_TRUE(counters["learner-ppo"].contains("ppo_iterations")) << r.output;
  EXPECT_FALSE(counters["learner-ppo"].contains("replay_size")) << r.output;
}

}  // namespace
}  // namespace pursuit::services
