#include "pursuit/services/learner_service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <sstream>
#include <thread>

#include "pursuit/core/checkpoint_store.hpp"
#include "pursuit/core/sha256.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/learn/checkpoint_description.hpp"
#include "pursuit/robots/policies.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

using transport::Purpose;

namespace {
constexpr int kCheckpointsKept = 3;  // the store keeps the newest 3 checkpoints
}  // namespace

LearnerService::LearnerService(transport::Participant& participant, LearnerOptions options)
    : id_(options.service_id.empty() ? MakeServiceId("learner") : options.service_id),
      actions_out_(participant, topics::kAction, Purpose::kControl),
      command_reader_(participant, topics::kEpisodeCommand, Purpose::kControl,
                      [this](msg::EpisodeCommand&& c) { OnCommand(std::move(c)); }),
      observation_reader_(participant, topics::kObservation, Purpose::kControl,
                          [this](std::vector<msg::Observation>&& batch) {
                            OnObservations(std::move(batch));
                          }),
      experience_reader_(participant, topics::kExperience, Purpose::kExperience,
                         [this](msg::Experience&& e) { OnExperience(std::move(e)); }),
      status_(participant, ServiceIdentity{id_, "learner", 0}, [this] { return CountersNow(); }) {
  learning_ = options.learning;
  origin_.experiment = options.experiment_name;
  origin_.experiment_yaml = options.experiment_yaml;
  origin_.trained_scenario = options.trained_scenario;
  const auto known = robots::KnownPolicies(robots::Robots());
  const auto& names = options.behaviours.empty() ? known : options.behaviours;
  for (const auto& b : names) {
    if (std::find(known.begin(), known.end(), b) == known.end()) {  // before we go live
      throw core::UsageError("unknown policy '" + b +
                             "'; known policies: " + core::JoinNames(known));
    }
    behaviours_.insert(b);
  }
  if (behaviours_.count("wfnn") != 0) {
    wfnn_ = std::make_shared<learn::WfnnLearner>(learning_.wfnn);
    trainer_ = std::thread([this] { TrainLoop(); });
  }
  if (behaviours_.count("ppo") != 0) {
    ppo_ = std::make_unique<learn::PpoOnPolicyHost>(
        std::make_unique<learn::PpoLearner>(learning_.ppo), learning_.ppo_iterations);
    ppo_version_ = ppo_->Learner().Version();
    ppo_watchdog_ = std::thread([this] { PpoWatchdog(); });
    hosts_ppo_ = true;
  }
  checkpoints_ = std::make_unique<
      transport::Replier<msg::CheckpointRequestPubSubType, msg::CheckpointReplyPubSubType>>(
      participant, "pursuit/learner/checkpoint",
      [this](const msg::CheckpointRequest& r) { return WriteCheckpoint(r); });
}

LearnerService::~LearnerService() {
  Stop();
  checkpoints_.reset();
  train_cv_.notify_all();
  if (trainer_.joinable()) trainer_.join();
  if (ppo_watchdog_.joinable()) ppo_watchdog_.join();
}

void LearnerService::OnExperience(msg::Experience&& e) {
  size_t added = 0;
  std::vector<msg::Transition> on_policy;
  {
    std::lock_guard<std::mutex> lock(seen_mutex_);
    const auto wfnn = Wfnn();
    for (const auto& t : e.transitions()) {
      if (!seen_transitions_.FirstTime(t.episode_id(), t.attempt(), t.step())) {
        ++duplicate_transitions_;
        continue;
      }
      if (ppo_ && t.behaviour() == "ppo") {
        on_policy.push_back(t);
        continue;
      }
      if (wfnn && static_cast<int>(t.observation().size()) == wfnn->ObservationSize() &&
          static_cast<int>(t.action().size()) == wfnn->ActionSize() &&
          t.next_observation().size() == t.observation().size()) {
        const auto vec = [](const std::vector<float>& v) {
          Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
          for (size_t i = 0; i < v.size(); ++i) out(static_cast<Eigen::Index>(i)) = v[i];
          return out;
        };
        if (wfnn->Add(vec(t.observation()), vec(t.action()), t.reward(),
                       vec(t.next_observation()), t.terminated())) {
          ++added;
        }
      }
    }
    transitions_ += e.transitions().size();
    ++experience_batches_;
  }
  if (!on_policy.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      PpoOutcomes(on_policy);
    } catch (const std::exception& ex) {  // never across the DDS callback
      core::Logger("learner")->error("ppo: {}", ex.what());
    }
  }
  if (added > 0) {
    std::lock_guard<std::mutex> lock(train_mutex_);
    (e.replay_at_barrier() ? deferred_owed_ : updates_owed_) +=
        learning_.replay_ratio * static_cast<double>(added);
    train_cv_.notify_all();
  }
}

void LearnerService::TrainLoop() {
  constexpr int kChunk = 64;  // updates between checks of the stop flag and the debt
  while (!StopRequested()) {
    int n = 0;
    std::shared_ptr<learn::WfnnLearner> wfnn;
    {
      std::unique_lock<std::mutex> lock(train_mutex_);
      train_cv_.wait_for(lock, std::chrono::milliseconds(100), [this] {
        return StopRequested() ||
               (updates_owed_ >= 1.0 &&
                static_cast<int>(wfnn_->ReplaySize()) >= learning_.min_replay);
      });
      if (StopRequested()) return;
      if (updates_owed_ < 1.0 || static_cast<int>(wfnn_->ReplaySize()) < learning_.min_replay) {
        continue;
      }
      n = static_cast<int>(std::min<double>(kChunk, updates_owed_));
      wfnn = wfnn_;
    }
    const auto stats = wfnn->TrainSteps(n);
    updates_ += static_cast<uint64_t>(stats.updates);
    std::lock_guard<std::mutex> lock(train_mutex_);
    updates_owed_ = std::max(0.0, updates_owed_ - n);  // a restore may have cleared the debt
    train_cv_.notify_all();
  }
}

namespace {
Eigen::VectorXd ToVector(const std::vector<float>& v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) out(static_cast<Eigen::Index>(i)) = v[i];
  return out;
}
}  // namespace

void LearnerService::PpoOutcomes(const std::vector<msg::Transition>& transitions) {
  const double now = core::MonotonicSeconds();
  for (const auto& t : transitions) {
    if (static_cast<int>(t.next_observation().size()) != ppo_->Learner().ObservationSize()) {
      continue;
    }
    const auto stats =
        ppo_->AddOutcome({t.episode_id(), t.attempt(), t.step()}, t.reward(), t.terminated(),
                         t.truncated(), ToVector(t.next_observation()), now);
    if (stats) AfterPpoUpdate(*stats);
  }
}

void LearnerService::AfterPpoUpdate(const learn::PpoUpdateStats& stats) {
  ppo_iterations_ = stats.iteration;
  ppo_version_ = ppo_->Learner().Version();
  ppo_last_entropy_ = stats.entropy;
  ppo_last_kl_ = stats.kl;
  core::Logger("learner")
      ->debug("ppo iteration {}: {} steps, {} segments, entropy {:.3f}, kl {:.4f}, value loss {:.4f}",
              stats.iteration, stats.steps, stats.segments, stats.entropy, stats.kl,
              stats.value_loss);
  ReleaseHeldPpo();
}

void LearnerService::ReleaseHeldPpo() {
  // The envs held at the batch's end continue with the new version.
  std::vector<msg::Observation> held = std::move(ppo_held_);
  ppo_held_.clear();
  ppo_held_count_ = 0;
  if (!held.empty()) ActOn(held);
}

void LearnerService::ActPpo(const std::vector<const msg::Observation*>& rows) {
  const int quota = ppo_->Quota();
  const size_t n = std::min(rows.size(), static_cast<size_t>(std::max(0, quota)));
  if (n > 0) {
    std::vector<const msg::Observation*> acting(rows.begin(),
                                                rows.begin() + static_cast<ptrdiff_t>(n));
    std::vector<learn::PpoStepKey> keys;
    keys.reserve(n);
    for (const auto* o : acting) keys.push_back({o->episode_id(), o->attempt(), o->step()});
    const learn::Matrix out = ppo_->Act(keys, ObservationRows(acting, ppo_->Learner().ObservationSize()));
    ++batches_;
    const unsigned version = ppo_->Learner().Version();
    for (size_t i = 0; i < n; ++i) {
      actions_out_.Write(MakeAction(*acting[i], out, static_cast<Eigen::Index>(i), "ppo", version));
      ++actions_;
    }
  }
  for (size_t i = n; i < rows.size(); ++i) ppo_held_.push_back(*rows[i]);
  ppo_held_count_ = ppo_held_.size();
}

void LearnerService::PpoWatchdog() {
  // Outcomes that never come (an attempt abandoned after a fault) must not stall learning.
  constexpr double kOutcomeTimeoutS = 5.0;
  while (!StopRequested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      const auto stats = ppo_->Expire(core::MonotonicSeconds(), kOutcomeTimeoutS);
      if (stats) {
        core::Logger("learner")->warn("ppo: outcomes of {} step(s) never came; updated with {}",
                                      ppo_->Counters().abandoned_steps, stats->steps);
        AfterPpoUpdate(*stats);
      } else if (ppo_->Quota() > 0 && !ppo_held_.empty()) {
        ReleaseHeldPpo();  // an expired batch with nothing to learn from starts again
      }
    } catch (const std::exception& e) {
      core::Logger("learner")->error("ppo watchdog: {}", e.what());
    }
  }
}

namespace {
// The store of a request: the directory of `path` (`<run>/checkpoints/latest` -> checkpoints/).
core::CheckpointStore StoreOf(const msg::CheckpointRequest& request) {
  const std::filesystem::path path(request.path());
  return core::CheckpointStore(path.has_parent_path() ? path.parent_path().string() : ".",
                               kCheckpointsKept, "learner");
}

// Fault injection for the tests of a learner killed while it writes a checkpoint:
// PURSUIT_FAULT_CHECKPOINT_PAUSE=<seq>:<seconds> makes checkpoint <seq> pause that long between
// its parts and its manifest. Unset (always, outside those tests), it does nothing.
std::function<void(uint64_t)> FaultPauseAfterParts() {
  const char* env = std::getenv("PURSUIT_FAULT_CHECKPOINT_PAUSE");
  unsigned long long at_seq = 0;
  double pause_s = 0.0;
  if (env == nullptr || std::sscanf(env, "%llu:%lf", &at_seq, &pause_s) != 2 || pause_s <= 0.0) {
    return {};
  }
  return [at_seq, pause_s](uint64_t seq) {
    if (seq != at_seq) return;
    core::Logger("learner")->warn(
        "fault injection: checkpoint {} pauses {:.1f} s before its manifest", seq, pause_s);
    std::this_thread::sleep_for(std::chrono::duration<double>(pause_s));
  };
}

// `learner_bytes` preceded by what the checkpoint is and where it was trained (`origin`).
std::string Described(learn::CheckpointDescription d, const std::string& algorithm,
                      int observation_size, const std::vector<double>& action_low,
                      const std::vector<double>& action_high, const std::string& learner_bytes) {
  d.algorithm = algorithm;
  d.observation_size = observation_size;
  d.action_low = action_low;
  d.action_high = action_high;
  return learn::DescribeCheckpoint(d, learner_bytes);
}

std::vector<core::CheckpointPart> Parts(std::string learner, const std::string& ledger) {
  return {{"learner", std::move(learner)}, {"ledger", ledger.empty() ? "{}" : ledger}};
}
}  // namespace

std::shared_ptr<learn::WfnnLearner> LearnerService::Wfnn() const {
  std::lock_guard<std::mutex> lock(wfnn_mutex_);
  return wfnn_;
}

msg::CheckpointReply LearnerService::WriteCheckpoint(const msg::CheckpointRequest& request) {
  if (request.restore()) return RestoreCheckpoint(request);
  msg::CheckpointReply reply;
  try {
    if (request.behaviour() == "ppo" && ppo_) {
      // The coordinator stops after the last batch's steps: wait for that update.
      const double until = core::MonotonicSeconds() + 30.0;
      while (!StopRequested() && core::MonotonicSeconds() < until) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (ppo_->Done()) break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      const core::Stopwatch watch;
      std::lock_guard<std::mutex> lock(mutex_);
      std::ostringstream learner_bytes;
      ppo_->Learner().Serialize(learner_bytes);
      const auto& ppo_config = learning_.ppo;
      const std::string bytes =
          Described(origin_, request.behaviour(), ppo_config.observation_size,
                    ppo_config.action_low, ppo_config.action_high, learner_bytes.str());
      auto store = StoreOf(request);
      const std::string sha = core::Sha256Hex(bytes);
      const uint64_t seq = store.Save(Parts(bytes, request.ledger()), FaultPauseAfterParts());
      reply.status(0);
      reply.path(store.PartPath(seq, "learner"));
      reply.seq(seq);
      reply.sha256(sha);
      reply.updates(static_cast<uint64_t>(ppo_->Learner().Iterations()));
      reply.transitions(static_cast<uint64_t>(ppo_->Counters().paired));
      reply.version(ppo_->Learner().Version());
      reply.seconds(watch.Seconds());
      core::Logger("learner")->info("checkpoint {} written: {} ppo iterations", reply.path(),
                                    ppo_->Learner().Iterations());
      return reply;
    }
    const auto wfnn = Wfnn();
    if (request.behaviour() != "wfnn" || !wfnn) {
      throw core::UsageError("learner " + id_ + " has no learning behaviour '" +
                             request.behaviour() + "'; it hosts: " +
                             std::string(wfnn ? "wfnn" : "") + (ppo_ ? " ppo" : ""));
    }
    // Every transition the coordinator published before asking must be in the buffer.
    const double receipt_until = core::MonotonicSeconds() + 60.0;
    while (transitions_.load() < request.expect_transitions() && !StopRequested() &&
           core::MonotonicSeconds() < receipt_until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (transitions_.load() < request.expect_transitions()) {
      throw std::runtime_error("only " + std::to_string(transitions_.load()) + " of the " +
                               std::to_string(request.expect_transitions()) +
                               " transitions published arrived within 60 s");
    }
    // Pay the replay debt first, so the checkpoint reflects every transition received.
    {
      std::unique_lock<std::mutex> lock(train_mutex_);
      updates_owed_ += deferred_owed_;  // a sync_replay batch's debt falls due now
      deferred_owed_ = 0.0;
      train_cv_.notify_all();
      train_cv_.wait_for(lock, std::chrono::seconds(600), [this] {
        return StopRequested() || updates_owed_ < 1.0 ||
               static_cast<int>(wfnn_->ReplaySize()) < learning_.min_replay;
      });
    }
    const core::Stopwatch watch;
    wfnn->Publish();
    if (request.barrier()) {  // train.sync_replay: the next batch acts with these weights
      reply.status(0);
      reply.updates(wfnn->UpdateCount());
      reply.transitions(wfnn->ReplaySize());
      reply.version(wfnn->Version());
      reply.seconds(watch.Seconds());
      return reply;
    }
    const std::string bytes =
        Described(origin_, request.behaviour(), learning_.wfnn.state_size,
                  learning_.wfnn.action_low, learning_.wfnn.action_high, wfnn->Serialize());
    auto store = StoreOf(request);
    const uint64_t seq = store.Save(Parts(bytes, request.ledger()), FaultPauseAfterParts());
    reply.status(0);
    reply.path(store.PartPath(seq, "learner"));
    reply.seq(seq);
    reply.sha256(core::Sha256Hex(bytes));
    reply.updates(wfnn->UpdateCount());
    reply.transitions(wfnn->ReplaySize());
    reply.version(wfnn->Version());
    reply.seconds(watch.Seconds());
    core::Logger("learner")->info(
        "checkpoint {} written: {} updates, {} transitions, {} bytes in {:.3f} s", reply.path(),
        wfnn->UpdateCount(), wfnn->ReplaySize(), bytes.size(), reply.seconds());
  } catch (const std::exception& e) {
    reply.status(1);
    reply.error(e.what());
  }
  return reply;
}

msg::CheckpointReply LearnerService::RestoreCheckpoint(const msg::CheckpointRequest& request) {
  msg::CheckpointReply reply;
  try {
    if (request.behaviour() != "wfnn" || !Wfnn()) {
      throw core::UsageError("learner " + id_ + " cannot restore behaviour '" +
                             request.behaviour() + "': resuming supports wfnn" +
                             std::string(Wfnn() ? "" : ", which it does not host"));
    }
    const core::Stopwatch watch;
    const auto store = StoreOf(request);
    const auto loaded = store.LoadNewestValid();
    if (!loaded) {
      std::string why;
      for (const auto& w : store.Warnings()) why += "; " + w;
      throw std::runtime_error("no valid checkpoint in " + store.Directory() + why);
    }
    if (request.seq() != 0 && loaded->seq != request.seq()) {
      throw std::runtime_error("the newest valid checkpoint in " + store.Directory() + " is " +
                               std::to_string(loaded->seq) + ", not " +
                               std::to_string(request.seq()) + " as the coordinator read it");
    }
    const std::string& bytes = loaded->parts.at("learner");
    std::shared_ptr<learn::WfnnLearner> restored;
    std::optional<learn::CheckpointDescription> description;
    try {
      const learn::DescribedCheckpoint split = learn::SplitCheckpoint(bytes);
      description = split.description;
      restored = learn::WfnnLearner::Deserialize(std::string(split.learner_bytes));
      restored->CheckCompatible(learning_.wfnn.state_size, learning_.wfnn.action_size);
    } catch (const std::invalid_argument& e) {
      throw core::UsageError("checkpoint " + store.PartPath(loaded->seq, "learner") + ": " +
                             e.what());
    }
    // Before it acts or learns: what was restored, byte for byte (with its description).
    const std::string again = description
                                  ? learn::DescribeCheckpoint(*description, restored->Serialize())
                                  : restored->Serialize();
    {
      std::scoped_lock lock(mutex_, seen_mutex_, train_mutex_);
      std::lock_guard<std::mutex> ptr_lock(wfnn_mutex_);
      // Versions go on above both the dead learner's (the coordinator's floor) and our own
      // (a coordinator that was restarted while this learner lived on).
      restored->RaiseVersionTo(std::max<unsigned>(request.min_version(), wfnn_ ? wfnn_->Version() : 0));
      wfnn_ = restored;
      // Counts restart with the restored buffer: the episodes committed after the checkpoint
      // run again with their ids and attempt numbers, and must not count as duplicates.
      seen_transitions_.Clear();
      transitions_ = 0;
      updates_owed_ = 0.0;
      deferred_owed_ = 0.0;
      updates_ = restored->UpdateCount();
    }
    reply.status(0);
    reply.path(store.PartPath(loaded->seq, "learner"));
    reply.seq(loaded->seq);
    reply.sha256(core::Sha256Hex(again));
    reply.identical(again == bytes);
    reply.updates(restored->UpdateCount());
    reply.transitions(restored->ReplaySize());
    reply.version(restored->Version());
    reply.seconds(watch.Seconds());
    core::Logger("learner")->info(
        "restored checkpoint {}: {} updates, {} transitions, {} bytes in {:.3f} s{}", reply.path(),
        restored->UpdateCount(), restored->ReplaySize(), bytes.size(), reply.seconds(),
        reply.identical() ? "" : " (re-serialised bytes DIFFER from the loaded ones)");
  } catch (const std::exception& e) {
    reply.status(1);
    reply.error(e.what());
  }
  return reply;
}

Counters LearnerService::CountersNow() const {
  Counters counters{{"actions", static_cast<double>(actions_.load())},
                    {"batches", static_cast<double>(batches_.load())},
                    {"transitions_received", static_cast<double>(transitions_.load())},
                    {"experience_batches", static_cast<double>(experience_batches_.load())},
                    {"duplicate_transitions", static_cast<double>(duplicate_transitions_.load())}};
  // Each hosted learner's own counters, and only those of the learners hosted here.
  if (const auto wfnn = Wfnn()) {
    counters.push_back({"replay_updates", static_cast<double>(updates_.load())});
    counters.push_back({"replay_size", static_cast<double>(wfnn->ReplaySize())});
    counters.push_back({"policy_version", static_cast<double>(wfnn->Version())});
  }
  if (hosts_ppo_) {  // ppo_ itself is guarded by mutex_
    counters.push_back({"ppo_iterations", static_cast<double>(ppo_iterations_.load())});
    counters.push_back({"ppo_version", static_cast<double>(ppo_version_.load())});
    counters.push_back({"ppo_held_observations", static_cast<double>(ppo_held_count_.load())});
    counters.push_back({"ppo_entropy", ppo_last_entropy_.load()});
    counters.push_back({"ppo_kl", ppo_last_kl_.load()});
  }
  return counters;
}

learn::Policy& LearnerService::PolicyFor(const std::string& behaviour,
                                         const std::string& calibration_key,
                                         const msg::EpisodeCommand& command) {
  if (behaviour == "wfnn" && wfnn_) return *wfnn_;  // one network for every env
  const std::string key = behaviour + "\n" + calibration_key;
  auto it = policies_.find(key);
  if (it == policies_.end()) {
    const auto scenario =
        robots::Robots().Build(command.scenario(), command.scenario_yaml(), "episode command");
    it = policies_.emplace(key, robots::MakePolicy(behaviour, *scenario, robots::Robots())).first;
  }
  return *it->second;
}

void LearnerService::ActOn(std::vector<msg::Observation>& batch) {
  // Group rows by policy so that each policy runs once over all its envs.
  std::map<std::string, std::vector<const msg::Observation*>> groups;
  std::map<std::string, learn::Policy*> group_policy;
  std::vector<msg::Observation> still_waiting;
  for (auto& obs : batch) {
    auto c = commands_.find(obs.env_id());
    if (c == commands_.end() || c->second.episode_id() != obs.episode_id() ||
        c->second.attempt() != obs.attempt()) {
      still_waiting.push_back(std::move(obs));
      continue;
    }
    const std::string key = obs.behaviour() + "\n" + c->second.scenario() + "\n" +
                            c->second.scenario_yaml();
    if (ppo_ && obs.behaviour() == "ppo") {
      groups["ppo"].push_back(&obs);
      continue;
    }
    try {
      group_policy[key] = &PolicyFor(obs.behaviour(), key, c->second);
      groups[key].push_back(&obs);
    } catch (const std::exception& e) {
      core::Logger("learner")->error("episode {}: {}", obs.episode_id(), e.what());
    }
  }
  for (auto& [key, rows] : groups) {
    if (key == "ppo" && ppo_) {
      ActPpo(rows);
      continue;
    }
    learn::Policy& policy = *group_policy[key];
    const learn::Matrix observations = ObservationRows(rows, policy.ObservationSize());
    learn::Matrix out;
    if (auto* wfnn = dynamic_cast<learn::WfnnLearner*>(&policy)) {
      std::vector<learn::WfnnLearner::NoiseKey> noise_keys;  // noise by episode and step
      for (const auto* o : rows) noise_keys.push_back({o->episode_id(), o->step()});
      out = wfnn->Act(observations, noise_keys);
    } else {
      out = policy.Act(observations);
    }
    ++batches_;
    for (size_t i = 0; i < rows.size(); ++i) {
      actions_out_.Write(MakeAction(*rows[i], out, static_cast<Eigen::Index>(i),
                                    rows[i]->behaviour(), policy.Version()));
      ++actions_;
    }
  }
  // Observations whose command has not arrived yet wait for it (bounded: stale ones of other
  // runs must not pile up).
  // Appended, not assigned: ActOn also runs for released PPO observations while others wait.
  constexpr size_t kMaxWaiting = 4096;
  for (auto& o : still_waiting) waiting_.push_back(std::move(o));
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
    std::vector<msg::Observation> batch = std::move(waiting_);
    waiting_.clear();
    ActOn(batch);
  }
}

void LearnerService::OnObservations(std::vector<msg::Observation>&& batch) {
  std::vector<msg::Observation> mine;
  mine.reserve(batch.size());
  for (auto& o : batch) {
    if (!o.terminal() && o.actor() == topics::kLearnerActor && behaviours_.count(o.behaviour())) {
      mine.push_back(std::move(o));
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

void LearnerService::Run() {
  core::Logger("learner")->info("{} hosting {} behaviour(s)", id_, behaviours_.size());
  WaitForStop();
  status_.PublishNow("stopping");
}

}  // namespace pursuit::services
