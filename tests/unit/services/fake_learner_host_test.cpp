// The learner service hosts a learner it has never heard of: one registered from this test
// under the name "fake". It answers rows up to the learner's quota and holds the rest until the
// learner reports an update, hands it each transition once, lists its counters in its status,
// and writes and restores its checkpoints, all without naming it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "pursuit/core/checkpoint_store.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/learn/checkpoint_description.hpp"
#include "pursuit/learn/hosted_learner.hpp"
#include "pursuit/learn/learners.hpp"
#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/msg/experiencePubSubTypes.h"
#include "pursuit/msg/learnerPubSubTypes.h"
#include "pursuit/services/learner_service.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/services/topics.hpp"
#include "pursuit/transport/reader.hpp"
#include "pursuit/transport/request_reply.hpp"
#include "pursuit/transport/writer.hpp"
#include "../../integration/hosted_service.hpp"

namespace pursuit::services {
namespace {

using namespace std::chrono_literals;

// Acts a = 0.5 * first feature; answers two rows per version; updates (version + 1) after every
// two transitions of its own behaviour. Its checkpoint is "fake <version> <received>".
class FakeLearner final : public learn::HostedLearner {
 public:
  std::string Name() const override { return "fake"; }
  learn::LearnerSpec Spec() const override { return {2, {-1.0}, {1.0}, 0.1, {}, {}}; }
  size_t Quota() const override { return quota_; }
  learn::Matrix Act(const std::vector<learn::StepKey>& keys, const learn::Matrix& obs) override {
    EXPECT_LE(keys.size(), quota_);
    quota_ -= keys.size();
    learn::Matrix out(obs.rows(), 1);
    for (Eigen::Index r = 0; r < obs.rows(); ++r) out(r, 0) = 0.5 * obs(r, 0);
    return out;
  }
  unsigned Version() const override { return version_; }
  bool Receive(const learn::ExperienceStep& s, bool, double) override {
    if (s.behaviour != "fake") return false;
    if (++received_ % 2 != 0) return false;
    ++version_;
    quota_ = 2;
    return true;
  }
  bool Work(double max_wait_s, const std::function<bool()>&) override {
    std::this_thread::sleep_for(std::chrono::duration<double>(max_wait_s));
    return false;
  }
  learn::LearnerState Checkpoint(const learn::CheckpointPoint& point,
                                 const std::function<bool()>&) override {
    return {point.barrier ? "" : Bytes(), received_, received_, version_};
  }
  learn::LearnerState Restore(const std::string& bytes, unsigned min_version) override {
    unsigned version = 0;
    uint64_t received = 0;
    if (std::sscanf(bytes.c_str(), "fake %u %lu", &version, &received) != 2) {
      throw core::UsageError("not a fake checkpoint");
    }
    const std::string again = Bytes(version, received);
    version_ = std::max(version, min_version);
    received_ = received;
    return {again, received, received, version_};
  }
  learn::LearnerCounters Counters() const override {
    return {{"fake_received", static_cast<double>(received_.load())}};
  }

 private:
  std::string Bytes() const { return Bytes(version_, received_); }
  static std::string Bytes(unsigned version, uint64_t received) {
    return "fake " + std::to_string(version) + " " + std::to_string(received);
  }
  std::atomic<size_t> quota_{2};
  std::atomic<unsigned> version_{1};
  std::atomic<uint64_t> received_{0};
};

constexpr const char* kSimulator = "sim-fake-learner-test";

msg::EpisodeCommand Command(uint32_t env) {
  msg::EpisodeCommand c;
  c.env_id(env);
  c.simulator_id(kSimulator);  // the learner acts only on rows from the episode's simulator
  c.episode_id(100 + env);
  c.attempt(0);
  c.scenario("toy/none");  // only hand-coded controllers look at the scenario
  c.behaviour("fake");
  c.actor(std::string(topics::kLearnerActor));
  return c;
}

msg::ObservationRow Observation(uint32_t env, uint32_t step, float feature) {
  msg::ObservationRow o;
  o.env_id(env);
  o.episode_id(100 + env);
  o.attempt(0);
  o.step(step);
  o.behaviour("fake");
  o.has_features(true);
  o.features({feature, 0.0F});
  return o;
}

msg::ObservationBatch Observations(std::vector<msg::ObservationRow> rows) {
  msg::ObservationBatch b;
  b.simulator_id(kSimulator);
  b.actor(std::string(topics::kLearnerActor));
  b.rows(std::move(rows));
  return b;
}

msg::Transition Transition(uint32_t env, uint32_t step) {
  msg::Transition t;
  t.episode_id(100 + env);
  t.attempt(0);
  t.step(step);
  t.behaviour("fake");
  t.observation({0.1F, 0.0F});
  t.action({0.05F});
  t.reward(1.0);
  t.next_observation({0.2F, 0.0F});
  return t;
}

struct Received {
  std::mutex mutex;
  std::vector<msg::ActionRow> actions;
  size_t Count() {
    std::lock_guard<std::mutex> lock(mutex);
    return actions.size();
  }
};

bool WaitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout = 10s) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!done() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
  return done();
}

double Counter(const PeerDirectory& peers, const std::string& name) {
  for (const auto& s : peers.Live("learner")) return CounterValue(s, name, -1.0);
  return -1.0;
}

TEST(LearnerHost, HostsALearnerRegisteredFromTheTestTree) {
  learn::RegisterLearner({"fake", /*on_policy=*/true, /*replays=*/true,
                          [](const learn::LearnerConfigs&) {
                            return std::make_unique<FakeLearner>();
                          },
                          {}, {}, {}});
  transport::Participant p({212, "fake-learner-test"});
  PeerDirectory peers(p);
  LearnerOptions options;
  options.service_id = "learner-fake";
  options.behaviours = {"fake"};
  testing::Hosted learner(std::make_unique<LearnerService>(p, options));
  Received received;
  // The learner answers on the topic of the simulator the observations came from.
  transport::Reader<msg::ActionBatchPubSubType> actions(
      p, topics::ActionTopic(kSimulator), transport::Purpose::kRouted, [&](msg::ActionBatch&& b) {
        std::lock_guard<std::mutex> lock(received.mutex);
        for (auto& a : b.rows()) received.actions.push_back(std::move(a));
      });
  transport::Writer<msg::EpisodeCommandPubSubType> commands(p, topics::kEpisodeCommand,
                                                            transport::Purpose::kControl);
  transport::Writer<msg::ObservationBatchPubSubType> observations(
      p, topics::ObservationTopic(topics::kLearnerActor), transport::Purpose::kRouted);
  transport::Writer<msg::ExperiencePubSubType> experience(p, topics::kExperience,
                                                          transport::Purpose::kExperience);
  ASSERT_TRUE(WaitFor([&] { return !peers.Live("learner").empty(); }, 30s));
  ASSERT_TRUE(WaitFor([&] {
    return commands.MatchedReaders() > 0 && observations.MatchedReaders() > 0 &&
           experience.MatchedReaders() > 0;
  }));

  // Three envs ask; the learner's quota is two rows, so one is held.
  for (uint32_t env = 0; env < 3; ++env) commands.Write(Command(env));
  std::this_thread::sleep_for(200ms);
  observations.Write(Observations(
      {Observation(0, 0, 0.4F), Observation(1, 0, 0.4F), Observation(2, 0, 0.4F)}));
  ASSERT_TRUE(WaitFor([&] { return received.Count() >= 2; }));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(received.Count(), 2U);
  EXPECT_TRUE(WaitFor([&] { return Counter(peers, "fake_held_observations") == 1.0; }));
  {
    std::lock_guard<std::mutex> lock(received.mutex);
    EXPECT_FLOAT_EQ(received.actions[0].values().at(0), 0.2F);
    EXPECT_EQ(received.actions[0].policy_version(), 1U);
  }

  // Two transitions: the learner updates, and the held row is answered with the new version.
  msg::Experience batch;
  batch.coordinator_id("test");
  batch.transitions({Transition(0, 0), Transition(1, 0)});
  experience.Write(batch);
  ASSERT_TRUE(WaitFor([&] { return received.Count() == 3; }));
  {
    std::lock_guard<std::mutex> lock(received.mutex);
    EXPECT_EQ(received.actions[2].env_id(), 2U);
    EXPECT_EQ(received.actions[2].policy_version(), 2U);
  }
  // A second copy is counted as a duplicate and not handed to the learner.
  batch.batch_id(1);
  experience.Write(batch);
  EXPECT_TRUE(WaitFor([&] { return Counter(peers, "duplicate_transitions") == 2.0; }));
  EXPECT_EQ(Counter(peers, "fake_received"), 2.0);
  EXPECT_EQ(Counter(peers, "replay_size"), -1.0);  // no other learner's counters

  // Its checkpoint, described, through the store; and restored from it byte for byte.
  const std::string dir = ::testing::TempDir() + "/fake-learner-ckpt";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  transport::Requester<msg::CheckpointRequestPubSubType, msg::CheckpointReplyPubSubType> ckpt(
      p, "pursuit/learner/checkpoint", "fake-test");
  ASSERT_TRUE(ckpt.WaitForService(10s));
  msg::CheckpointRequest write;
  write.behaviour("fake");
  write.path(dir + "/latest");
  write.expect_transitions(4);
  write.ledger("{}");
  const auto written = ckpt.Call(write, 10s);
  ASSERT_TRUE(written.has_value());
  ASSERT_EQ(written->status(), 0) << written->error();
  EXPECT_EQ(written->version(), 2U);
  EXPECT_EQ(written->updates(), 2U);
  const auto stored = core::CheckpointStore(dir, 3, "learner").LoadNewestValid();
  ASSERT_TRUE(stored.has_value());
  const auto split = learn::SplitCheckpoint(stored->parts.at("learner"));
  ASSERT_TRUE(split.description.has_value());
  EXPECT_EQ(split.description->algorithm, "fake");
  EXPECT_EQ(split.description->observation_size, 2);
  EXPECT_EQ(std::string(split.learner_bytes), "fake 2 2");

  msg::CheckpointRequest restore;
  restore.behaviour("fake");
  restore.path(dir + "/latest");
  restore.restore(true);
  restore.min_version(7);
  const auto restored = ckpt.Call(restore, 10s);
  ASSERT_TRUE(restored.has_value());
  ASSERT_EQ(restored->status(), 0) << restored->error();
  EXPECT_TRUE(restored->identical());
  EXPECT_EQ(restored->version(), 7U);

  // A behaviour it does not host is refused, naming what it hosts.
  write.behaviour("wfnn");
  const auto refused = ckpt.Call(write, 10s);
  ASSERT_TRUE(refused.has_value());
  EXPECT_NE(refused->status(), 0);
  EXPECT_NE(refused->error().find("learners hosted: fake"), std::string::npos) << refused->error();
}

}  // namespace
}  // namespace pursuit::services
