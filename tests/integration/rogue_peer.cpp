// A hostile participant for the hostile-peer test (issue 15, docs/hostile-peers.md): it joins a
// domain without credentials or manners and, for as long as it is told, writes to every topic
// of the services what they must refuse. It reads the frames on the domain to learn the live
// episodes, so that it can send rows and actions that name them with a repeated, skipped or
// stale step or attempt, as well as rows of unknown episodes, malformed and oversize samples,
// samples of a foreign schema and floods of new keys. It never sends a well-formed sample for
// the step a live episode waits for, nor a command for a slot: nothing but authentication (the
// secure profile) can tell such a sample from the real one.
//
//   pursuit_rogue_peer --domain D --seconds S [--rate HZ] [--flood]
//
// Prints, at the end, a JSON object with the number of samples it wrote of each kind.

#include <atomic>
#include <memory>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "pursuit/core/clock.hpp"
#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/msg/experiencePubSubTypes.h"
#include "pursuit/msg/statusPubSubTypes.h"
#include "pursuit/services/topics.hpp"
#include "pursuit/transport/participant.hpp"
#include "pursuit/transport/reader.hpp"
#include "pursuit/transport/writer.hpp"

namespace pursuit {
namespace {

namespace topics = services::topics;
using transport::Purpose;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A live episode as its latest frame showed it.
struct Seen {
  std::string simulator_id;
  msg::SensorRow row;  // without its image
};

class Rogue {
 public:
  Rogue(transport::Participant& p, bool flood)
      : participant_(p),
        flood_(flood),
        frames_in_(p, topics::kSensorBatch, Purpose::kBatch,
                   [this](std::vector<msg::SensorBatch>&& b) { Learn(std::move(b)); }),
        status_in_(p, topics::kStatus, Purpose::kHeartbeat,
                   [this](msg::ServiceStatus&& s) { LearnService(std::move(s)); }),
        rows_in_(p, topics::ObservationTopic(topics::kLearnerActor), Purpose::kRouted,
                 [this](std::vector<msg::ObservationBatch>&& b) { LearnSizes(std::move(b)); }),
        commands_(p, topics::kEpisodeCommand, Purpose::kControl),
        frames_(p, topics::kSensorBatch, Purpose::kBatch),
        learner_rows_(p, topics::ObservationTopic(topics::kLearnerActor), Purpose::kRouted),
        watched_rows_(p, topics::WatchTopic(topics::kLearnerActor), Purpose::kRouted),
        experience_(p, topics::kExperience, Purpose::kExperience),
        status_(p, topics::kStatus, Purpose::kHeartbeat) {}

  void Tick() {
    const auto live = Live();
    AttackSimulators(live);
    AttackPerception(live);
    AttackActors(live);
    if (tick_ % 10 == 0) AttackLearnerExperience();
    if (tick_ % 4 == 0) AnnounceForeignServices();
    ++tick_;
  }

  nlohmann::json Sent() const {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [kind, n] : sent_) out[kind] = n;
    out["live_episodes_seen"] = episodes_seen_;
    return out;
  }

 private:
  void Learn(std::vector<msg::SensorBatch>&& batches) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& b : batches) {
      if (b.simulator_id().rfind("rogue", 0) == 0) continue;  // our own
      for (auto& r : b.rows()) {
        if (r.terminal() || !r.has_frame()) continue;
        r.data().clear();
        const auto key = std::make_pair(r.owner(), r.env_id());
        if (live_.count(key) == 0 || live_[key].row.episode_id() != r.episode_id()) {
          ++episodes_seen_;
        }
        live_[key] = Seen{b.simulator_id(), std::move(r)};
      }
    }
  }

  // The size of the features of each run's rows, so that rows of a repeated or skipped step can
  // have the right size and get past a size check to the step-order check.
  void LearnSizes(std::vector<msg::ObservationBatch>&& batches) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& b : batches) {
      for (const auto& r : b.rows()) {
        if (r.has_features() && r.owner() != "rogue-runner") {
          feature_sizes_[r.owner()] = r.features().size();
        }
      }
    }
  }

  size_t FeatureSizeOf(const std::string& owner) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = feature_sizes_.find(owner);
    return it == feature_sizes_.end() ? 8 : it->second;
  }

  void LearnService(msg::ServiceStatus&& s) {
    if (s.service_id().rfind("rogue", 0) == 0) return;
    std::lock_guard<std::mutex> lock(mutex_);
    services_[s.service_id()] = s.kind();
  }

  std::vector<Seen> Live() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Seen> out;
    for (const auto& [key, seen] : live_) out.push_back(seen);
    return out;
  }

  std::vector<std::string> ServicesOf(const std::string& kind) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    for (const auto& [id, k] : services_) {
      if (k == kind) out.push_back(id);
    }
    return out;
  }

  template <typename W, typename S>
  void Send(W& writer, const S& sample, const std::string& kind) {
    if (writer.Write(sample)) ++sent_[kind];
  }

  transport::Writer<msg::ActionBatchPubSubType>& ActionsTo(const std::string& simulator) {
    auto it = actions_.find(simulator);
    if (it == actions_.end()) {
      it = actions_
               .emplace(simulator, std::make_unique<transport::Writer<msg::ActionBatchPubSubType>>(
                                       participant_, topics::ActionTopic(simulator),
                                       Purpose::kRouted))
               .first;
    }
    return *it->second;
  }

  static msg::ActionRow ActionFor(const msg::SensorRow& r, uint32_t step, uint32_t attempt,
                                  std::vector<float> values) {
    msg::ActionRow a;
    a.env_id(r.env_id());
    a.episode_id(r.episode_id());
    a.attempt(attempt);
    a.step(step);
    a.values(std::move(values));
    return a;
  }

  // Actions of repeated, skipped and stale steps and attempts, of unknown episodes, with NaN,
  // and a batch with more rows than any simulator has slots; commands for busy slots, for slots
  // that do not exist, for attempts already run, and stops of episodes nobody runs.
  void AttackSimulators(const std::vector<Seen>& live) {
    for (const auto& s : live) {
      const auto& r = s.row;
      msg::ActionBatch b;
      b.simulator_id(s.simulator_id);
      if (r.step() > 0) b.rows().push_back(ActionFor(r, r.step() - 1, r.attempt(), {0.1F, 0.1F}));
      b.rows().push_back(ActionFor(r, r.step() + 3, r.attempt(), {0.1F, 0.1F}));
      Send(ActionsTo(s.simulator_id), b, "actions_out_of_order");
      b.rows().clear();
      b.rows().push_back(ActionFor(r, r.step(), r.attempt() + 7, {kNaN, kNaN}));
      msg::ActionRow unknown = ActionFor(r, r.step(), r.attempt(), {kNaN, 1e30F});
      unknown.episode_id(rng_());
      b.rows().push_back(unknown);
      Send(ActionsTo(s.simulator_id), b, "actions_stale_or_unknown");
      if (tick_ % 20 == 0) {
        b.rows().assign(5000, unknown);
        Send(ActionsTo(s.simulator_id), b, "action_batches_oversize");
      }
      msg::EpisodeCommand c;
      c.env_id(r.env_id());
      c.simulator_id(s.simulator_id);
      c.slot(0);
      c.episode_id(rng_());
      c.seed(rng_());
      c.scenario("head/swing");
      c.behaviour(r.behaviour());
      c.actor(r.actor());
      c.owner("rogue-runner");
      // (No well-formed command for a slot: to an idle slot it would be a new run's, and take
      // the slot like any run's.)
      c.slot(1000 + static_cast<uint32_t>(tick_ % 7));
      Send(commands_, c, "commands_no_such_slot");
      c.slot(0);
      c.scenario("nowhere/none");
      Send(commands_, c, "commands_unknown_scenario");
      c.scenario("head/swing");
      c.scenario_yaml(std::string(200 * 1024, '#'));
      Send(commands_, c, "commands_oversize_overrides");
      c.scenario_yaml("");
      msg::EpisodeCommand stale = c;  // its own run's episode, an attempt that already ran
      stale.scenario("head/swing");
      stale.episode_id(r.episode_id());
      stale.attempt(r.attempt());
      stale.owner(r.owner());
      stale.env_id(r.env_id());
      Send(commands_, stale, "commands_stale_attempt");
      msg::EpisodeCommand stop = c;
      stop.stop(true);
      stop.episode_id(rng_());
      Send(commands_, stop, "stops_unknown_episode");
      stop.episode_id(r.episode_id());  // a live episode's attempt, but not its run's stop
      stop.attempt(r.attempt());
      Send(commands_, stop, "stops_of_another_run");
    }
  }

  // Frames that are malformed (sizes, NaN proprioception, an unknown robot, oversize), frames
  // of live episodes with a repeated step, a batch with too many rows, and rows for actors that
  // do not exist (each would be a topic and a writer to them).
  void AttackPerception(const std::vector<Seen>& live) {
    msg::SensorBatch b;
    b.simulator_id("rogue-simulator");
    msg::SensorRow row;
    row.env_id(9000 + static_cast<uint32_t>(tick_ % 50));
    row.episode_id(rng_());
    row.owner("rogue-runner");
    row.actor(topics::kLearnerActor);
    row.robot("head");
    row.behaviour("wfnn");
    row.has_frame(true);
    row.width(64);
    row.height(48);
    row.encoding("mono8");
    // Each row an episode of its own: rows of one attempt after its first are out of step order.
    const auto push = [&](msg::SensorRow r) {
      r.episode_id(rng_());
      b.rows().push_back(std::move(r));
    };
    row.data().assign(100, 7);  // not 64 x 48
    push(row);
    row.data().assign(64 * 48, 7);
    row.proprioception({1.0, std::nan("")});
    push(row);
    row.proprioception({});
    row.robot("hovercraft");
    push(row);
    row.robot("head");
    row.width(60000);
    push(row);
    row.width(64);
    for (const auto& s : live) {  // a live episode's last step again, with a blank frame
      if (s.row.step() == 0) continue;
      msg::SensorRow again = s.row;
      again.step(s.row.step() - 1);
      again.width(64);
      again.height(48);
      again.encoding("mono8");
      again.data().assign(64 * 48, 0);
      b.rows().push_back(again);
    }
    row.actor("rogue-actor-" + std::to_string(tick_ % 100));  // a frame perception can use
    push(row);
    msg::SensorRow skipped = b.rows().back();  // and the same episode, steps later
    skipped.step(7);
    b.rows().push_back(skipped);
    Send(frames_, b, "frame_batches_malformed");
    if (tick_ % 20 == 0) {
      b.rows().assign(2000, row);
      Send(frames_, b, "frame_batches_oversize");
    }
  }

  // Observation rows to the learner's and the evaluators' topics: live episodes' steps again,
  // skipped ahead, with NaN features, with features of another size, for unknown episodes, and
  // an oversize batch.
  void AttackActors(const std::vector<Seen>& live) {
    for (const auto& s : live) {
      const auto& r = s.row;
      msg::ObservationBatch b;
      b.simulator_id(s.simulator_id);
      b.actor(r.actor());
      msg::ObservationRow o;
      o.env_id(r.env_id());
      o.episode_id(r.episode_id());
      o.attempt(r.attempt());
      o.behaviour(r.behaviour());
      o.owner(r.owner());
      o.has_features(true);
      const size_t size = FeatureSizeOf(r.owner());
      o.features(std::vector<float>(size, 0.5F));
      if (r.step() > 0) {
        o.step(r.step() - 1);
        b.rows().push_back(o);
      }
      o.step(r.step() + 2);
      b.rows().push_back(o);
      o.step(r.step());
      o.features(std::vector<float>(size, kNaN));
      b.rows().push_back(o);
      o.features(std::vector<float>(size + 3, 0.5F));
      b.rows().push_back(o);
      o.features(std::vector<float>(size, 0.5F));
      o.episode_id(rng_());
      b.rows().push_back(o);
      o.episode_id(r.episode_id());
      o.attempt(r.attempt() + 3);
      b.rows().push_back(o);
      if (r.actor() == topics::kLearnerActor) {
        Send(learner_rows_, b, "observation_batches_malformed");
        Send(watched_rows_, b, "watched_batches_malformed");  // the coordinator's copy
      } else {
        Send(RowsTo(r.actor()), b, "observation_batches_malformed");
      }
      if (tick_ % 20 == 0) {
        b.rows().assign(3000, o);
        Send(learner_rows_, b, "observation_batches_oversize");
      }
    }
  }

  transport::Writer<msg::ObservationBatchPubSubType>& RowsTo(const std::string& actor) {
    auto it = actor_rows_.find(actor);
    if (it == actor_rows_.end()) {
      it = actor_rows_
               .emplace(actor,
                        std::make_unique<transport::Writer<msg::ObservationBatchPubSubType>>(
                            participant_, topics::ObservationTopic(actor), Purpose::kRouted))
               .first;
    }
    return *it->second;
  }

  // Transitions no learner may take: NaN rewards, sizes of no learner, an absurd step, many.
  void AttackLearnerExperience() {
    msg::Experience e;
    e.coordinator_id("rogue-coordinator");
    e.batch_id(tick_);
    msg::Transition t;
    t.episode_id(rng_());
    t.behaviour("wfnn");
    t.observation(std::vector<float>(8, 0.1F));
    t.next_observation(std::vector<float>(8, 0.1F));
    t.action({0.0F, 0.0F});
    t.reward(std::nan(""));
    e.transitions().push_back(t);
    t.reward(1.0);
    t.observation(std::vector<float>(5, 0.1F));
    e.transitions().push_back(t);
    t.observation(std::vector<float>(8, kNaN));
    e.transitions().push_back(t);
    t.observation(std::vector<float>(8, 0.1F));
    t.action({0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F});
    e.transitions().push_back(t);
    t.step(4000000000U);
    e.transitions().push_back(t);
    Send(experience_, e, "experience_malformed");
    if (tick_ % 100 == 0) {
      e.transitions().assign(20000, e.transitions().front());
      Send(experience_, e, "experience_oversize");
    }
  }

  // A simulator with slots and a foreign schema hash, and a stream of services nobody runs.
  void AnnounceForeignServices() {
    msg::ServiceStatus s;
    s.service_id("rogue-simulator-foreign-schema");
    s.kind("simulator");
    s.host("nowhere");
    s.slots(8);
    s.schema_hash("0000000000000000");
    s.state("running");
    Send(status_, s, "status_foreign_schema");
    if (flood_) {
      s.service_id("rogue-service-" + std::to_string(tick_));
      Send(status_, s, "status_new_services");
    }
  }

  transport::Participant& participant_;
  bool flood_;
  std::mutex mutex_;
  std::map<std::pair<std::string, uint32_t>, Seen> live_;  // (owner, env) -> latest frame
  std::map<std::string, std::string> services_;             // id -> kind
  std::map<std::string, size_t> feature_sizes_;             // owner -> features per row
  uint64_t episodes_seen_ = 0;
  uint64_t tick_ = 0;
  std::mt19937_64 rng_{20261217};
  std::map<std::string, uint64_t> sent_;
  transport::Reader<msg::SensorBatchPubSubType> frames_in_;
  transport::Reader<msg::ServiceStatusPubSubType> status_in_;
  transport::Reader<msg::ObservationBatchPubSubType> rows_in_;
  transport::Writer<msg::EpisodeCommandPubSubType> commands_;
  transport::Writer<msg::SensorBatchPubSubType> frames_;
  transport::Writer<msg::ObservationBatchPubSubType> learner_rows_;
  transport::Writer<msg::ObservationBatchPubSubType> watched_rows_;
  transport::Writer<msg::ExperiencePubSubType> experience_;
  transport::Writer<msg::ServiceStatusPubSubType> status_;
  std::map<std::string, std::unique_ptr<transport::Writer<msg::ActionBatchPubSubType>>> actions_;
  std::map<std::string, std::unique_ptr<transport::Writer<msg::ObservationBatchPubSubType>>>
      actor_rows_;
};

}  // namespace
}  // namespace pursuit

int main(int argc, char** argv) {
  CLI::App app{"A hostile DDS participant: writes to every Pursuit topic what the services must "
               "refuse (tests/integration/hostile_peer_test.cpp)."};
  int domain = 0;
  double seconds = 10.0;
  double rate = 50.0;
  bool flood = false;
  app.add_option("--domain", domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
  app.add_option("--seconds", seconds, "how long to attack")->check(CLI::Range(0.1, 3600.0));
  app.add_option("--rate", rate, "rounds of attacks per second")->check(CLI::Range(1.0, 10000.0));
  app.add_flag("--flood", flood, "no pause between rounds, and a new service announced in each");
  CLI11_PARSE(app, argc, argv);
  pursuit::transport::Participant participant({domain, "pursuit-rogue"});
  pursuit::Rogue rogue(participant, flood);
  const double until = pursuit::core::MonotonicSeconds() + seconds;
  const auto period = std::chrono::duration<double>(1.0 / rate);
  while (pursuit::core::MonotonicSeconds() < until) {
    rogue.Tick();
    if (!flood) std::this_thread::sleep_for(period);
  }
  std::printf("%s\n", rogue.Sent().dump().c_str());
  return 0;
}
