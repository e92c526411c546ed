#include "pursuit/services/learner_service.hpp"

#include <algorithm>
#include <thread>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/learn/learners.hpp"
#include "pursuit/robots/policies.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

using transport::Purpose;

namespace {

constexpr double kWorkWaitS = 0.1;   // a learner's thread looks at the stop flag this often

Eigen::VectorXd ToVector(const std::vector<float>& v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) out(static_cast<Eigen::Index>(i)) = v[i];
  return out;
}

learn::ExperienceStep ToStep(const msg::Transition& t) {
  return {{t.episode_id(), t.attempt(), t.step()},
          t.behaviour(),
          ToVector(t.observation()),
          ToVector(t.action()),
          t.reward(),
          ToVector(t.next_observation()),
          t.terminated(),
          t.truncated()};
}

std::vector<std::string> HostedBehaviours(const std::vector<std::string>& asked) {
  const auto known = robots::KnownPolicies(robots::Robots());
  const auto& names = asked.empty() ? known : asked;
  for (const auto& b : names) {
    if (std::find(known.begin(), known.end(), b) == known.end()) {  // before we go live
      throw core::UsageError("unknown policy '" + b +
                             "'; known policies: " + core::JoinNames(known));
    }
  }
  return names;
}

}  // namespace

LearnerService::LearnerService(transport::Participant& participant, LearnerOptions options)
    : id_(options.service_id.empty() ? MakeServiceId("learner") : options.service_id),
      actions_out_(participant, topics::kActionBatchPrefix) {
  origin_.experiment = options.experiment_name;
  origin_.experiment_yaml = options.experiment_yaml;
  origin_.trained_scenario = options.trained_scenario;
  for (const auto& b : HostedBehaviours(options.behaviours)) {
    behaviours_.insert(b);
    const auto* traits = learn::FindLearner(b);
    if (traits == nullptr || !traits->host) continue;  // a hand-coded controller
    Hosted& hosted = learners_[b];
    hosted.learner = traits->host(options.learning);
    hosted.on_policy = traits->on_policy;
  }
  for (auto& [name, hosted] : learners_) {
    hosted.worker = std::thread([this, &hosted] { WorkLoop(hosted); });
  }
  command_reader_ = std::make_unique<transport::Reader<msg::EpisodeCommandPubSubType>>(
      participant, topics::kEpisodeCommand, Purpose::kControl,
      [this](msg::EpisodeCommand&& c) { OnCommand(std::move(c)); });
  observation_reader_ = std::make_unique<transport::Reader<msg::ObservationBatchPubSubType>>(
      participant, topics::ObservationTopic(topics::kLearnerActor), Purpose::kRouted,
      [this](std::vector<msg::ObservationBatch>&& b) { OnObservations(std::move(b)); });
  experience_reader_ = std::make_unique<transport::Reader<msg::ExperiencePubSubType>>(
      participant, topics::kExperience, Purpose::kExperience,
      [this](msg::Experience&& e) { OnExperience(std::move(e)); });
  status_ = std::make_unique<StatusPublisher>(participant, ServiceIdentity{id_, "learner", 0},
                                              [this] { return CountersNow(); });
  checkpoints_ = std::make_unique<
      transport::Replier<msg::CheckpointRequestPubSubType, msg::CheckpointReplyPubSubType>>(
      participant, "pursuit/learner/checkpoint",
      [this](const msg::CheckpointRequest& r) { return OnCheckpointRequest(r); });
}

LearnerService::~LearnerService() {
  Stop();
  checkpoints_.reset();
  experience_reader_.reset();
  observation_reader_.reset();
  command_reader_.reset();
  status_.reset();
  for (auto& [name, hosted] : learners_) {
    if (hosted.worker.joinable()) hosted.worker.join();
  }
}

void LearnerService::WorkLoop(Hosted& hosted) {
  const auto stopping = [this] { return StopRequested(); };
  while (!StopRequested()) {
    try {
      if (hosted.learner->Work(kWorkWaitS, stopping)) {
        std::lock_guard<std::mutex> lock(mutex_);
        ReleaseHeld(hosted);
      }
    } catch (const std::exception& e) {
      core::Logger("learner")->error("{}: {}", hosted.learner->Name(), e.what());
    }
  }
}

void LearnerService::OnExperience(msg::Experience&& e) {
  const double now = core::MonotonicSeconds();
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<learn::ExperienceStep> fresh;
  fresh.reserve(e.transitions().size());
  for (const auto& t : e.transitions()) {
    if (!seen_transitions_.FirstTime(t.episode_id(), t.attempt(), t.step())) {
      ++duplicate_transitions_;
      continue;
    }
    fresh.push_back(ToStep(t));
  }
  for (auto& [name, hosted] : learners_) {
    try {
      bool updated = false;
      for (const auto& step : fresh) {
        updated = hosted.learner->Receive(step, e.replay_at_barrier(), now) || updated;
      }
      if (updated) ReleaseHeld(hosted);
    } catch (const std::exception& ex) {  // never across the DDS callback
      core::Logger("learner")->error("{}: {}", name, ex.what());
    }
  }
  transitions_ += e.transitions().size();
  ++experience_batches_;
}

void LearnerService::ReleaseHeld(Hosted& hosted) {
  // The envs held at the batch's end continue with the new version.
  std::vector<PendingObservation> held = std::move(hosted.held);
  hosted.held.clear();
  hosted.held_count = 0;
  if (!held.empty()) ActOn(held);
}

learn::Policy& LearnerService::PolicyFor(const std::string& behaviour,
                                         const std::string& calibration_key,
                                         const msg::EpisodeCommand& command) {
  auto it = policies_.find(calibration_key);
  if (it == policies_.end()) {
    const auto scenario =
        robots::Robots().Build(command.scenario(), command.scenario_yaml(), "episode command");
    it = policies_.emplace(calibration_key, robots::MakePolicy(behaviour, *scenario, robots::Robots()))
             .first;
  }
  return *it->second;
}

void LearnerService::ActLearner(Hosted& hosted,
                                const std::vector<const PendingObservation*>& rows,
                                ActionBatches& out) {
  learn::HostedLearner& learner = *hosted.learner;
  const size_t n = std::min(rows.size(), learner.Quota());
  if (n > 0) {
    std::vector<const msg::ObservationRow*> acting;
    std::vector<learn::StepKey> keys;
    acting.reserve(n);
    keys.reserve(n);
    for (size_t i = 0; i < n; ++i) {
      const msg::ObservationRow& o = rows[i]->row;
      acting.push_back(&o);
      keys.push_back({o.episode_id(), o.attempt(), o.step()});
    }
    const learn::Matrix actions =
        learner.Act(keys, ObservationRows(acting, learner.ObservationSize()));
    ++batches_;
    const unsigned version = learner.Version();
    for (size_t i = 0; i < n; ++i) {
      out.Add(*rows[i], MakeActionRow(*acting[i], actions, static_cast<Eigen::Index>(i), version));
    }
  }
  for (size_t i = n; i < rows.size(); ++i) hosted.held.push_back(*rows[i]);
  hosted.held_count = hosted.held.size();
}

void LearnerService::ActPolicy(learn::Policy& policy,
                               const std::vector<const PendingObservation*>& rows,
                               ActionBatches& out) {
  std::vector<const msg::ObservationRow*> acting;
  acting.reserve(rows.size());
  for (const auto* r : rows) acting.push_back(&r->row);
  const learn::Matrix actions = policy.Act(ObservationRows(acting, policy.ObservationSize()));
  ++batches_;
  for (size_t i = 0; i < rows.size(); ++i) {
    out.Add(*rows[i],
            MakeActionRow(*acting[i], actions, static_cast<Eigen::Index>(i), policy.Version()));
  }
}

void LearnerService::ActOn(std::vector<PendingObservation>& batch) {
  // Group rows by policy so that each policy runs once over all its envs: a learner over every
  // env, a hand-coded controller per scenario it was calibrated for.
  std::map<std::string, std::vector<const PendingObservation*>> by_learner;
  std::map<std::string, std::vector<const PendingObservation*>> by_policy;
  std::map<std::string, learn::Policy*> policy_of;
  std::vector<PendingObservation> still_waiting;
  for (auto& pending : batch) {
    const msg::ObservationRow& obs = pending.row;
    auto c = commands_.find(obs.env_id());
    if (c == commands_.end() || c->second.episode_id() != obs.episode_id() ||
        c->second.attempt() != obs.attempt() || c->second.owner() != obs.owner()) {
      still_waiting.push_back(std::move(pending));
      continue;
    }
    if (learners_.count(obs.behaviour()) != 0) {
      by_learner[obs.behaviour()].push_back(&pending);
      continue;
    }
    const std::string key = obs.behaviour() + "\n" + c->second.scenario() + "\n" +
                            c->second.scenario_yaml();
    try {
      policy_of[key] = &PolicyFor(obs.behaviour(), key, c->second);
      by_policy[key].push_back(&pending);
    } catch (const std::exception& e) {
      core::Logger("learner")->error("episode {}: {}", obs.episode_id(), e.what());
    }
  }
  // Every row answered in this pass goes back in one ActionBatch per simulator.
  ActionBatches out(actions_out_);
  for (auto& [name, rows] : by_learner) ActLearner(learners_.at(name), rows, out);
  for (auto& [key, rows] : by_policy) ActPolicy(*policy_of.at(key), rows, out);
  actions_ += out.Send();
  // Observations whose command has not arrived yet wait for it, a little while: a command comes
  // within milliseconds of its episode's first row, and rows that never meet theirs (another
  // run's, replayed from the topic's history to a restarted learner) must not pile up. Bounded
  // too. Appended, not assigned: ActOn also runs for released held rows while others wait.
  constexpr double kMaxWaitS = 5.0;
  const double now = core::MonotonicSeconds();
  for (auto& o : still_waiting) {
    if (o.received_s == 0.0) o.received_s = now;
    if (now - o.received_s < kMaxWaitS) waiting_.push_back(std::move(o));
  }
  constexpr size_t kMaxWaiting = 4096;
  if (waiting_.size() > kMaxWaiting) {
    waiting_.erase(waiting_.begin(), waiting_.end() - static_cast<ptrdiff_t>(kMaxWaiting));
  }
}

void LearnerService::OnCommand(msg::EpisodeCommand&& command) {
  if (command.actor() != topics::kLearnerActor || behaviours_.count(command.behaviour()) == 0) {
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  commands_[command.env_id()] = std::move(command);
  if (!waiting_.empty()) {
    std::vector<PendingObservation> batch = std::move(waiting_);
    waiting_.clear();
    ActOn(batch);
  }
}

void LearnerService::OnObservations(std::vector<msg::ObservationBatch>&& batches) {
  std::vector<PendingObservation> mine;
  {
    std::vector<PendingObservation> rows;
    for (const auto& b : batches) AppendRowsToAnswer(b, rows);
    mine.reserve(rows.size());
    for (auto& r : rows) {
      if (behaviours_.count(r.row.behaviour()) != 0) mine.push_back(std::move(r));
    }
  }
  if (mine.empty()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& o : waiting_) mine.push_back(std::move(o));
  waiting_.clear();
  try {
    ActOn(mine);
  } catch (const std::exception& e) {  // never across the DDS callback
    core::Logger("learner")->error("acting failed: {}", e.what());
  }
}

Counters LearnerService::CountersNow() const {
  Counters counters{{"actions", static_cast<double>(actions_.load())},
                    {"batches", static_cast<double>(batches_.load())},
                    {"transitions_received", static_cast<double>(transitions_.load())},
                    {"experience_batches", static_cast<double>(experience_batches_.load())},
                    {"duplicate_transitions", static_cast<double>(duplicate_transitions_.load())}};
  // Each hosted learner's own counters, and only those of the learners hosted here.
  for (const auto& [name, hosted] : learners_) {
    for (auto& c : hosted.learner->Counters()) counters.push_back(std::move(c));
    if (hosted.on_policy) {
      counters.push_back({name + "_held_observations", static_cast<double>(hosted.held_count)});
    }
  }
  return counters;
}

void LearnerService::Run() {
  core::Logger("learner")->info("{} hosting {} behaviour(s)", id_, behaviours_.size());
  WaitForStop();
  status_->PublishNow("stopping");
}

}  // namespace pursuit::services
