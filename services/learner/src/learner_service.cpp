#include "pursuit/services/learner_service.hpp"

#include <algorithm>
#include <thread>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/eviction.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/learn/learners.hpp"
#include "pursuit/robots/policies.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/sample_limits.hpp"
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
      actions_out_(participant, topics::kActionBatchPrefix, kMaxSimulatorRoutes) {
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
      [this](std::vector<msg::ObservationBatch>&& b, std::vector<transport::WriterId>&& w) {
        OnObservations(std::move(b), w);
      });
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
  // Each hosted learner's sizes, once per batch; each transition checked once against each.
  std::vector<std::pair<int, size_t>> sizes;
  for (const auto& [name, hosted] : learners_) {
    const learn::LearnerSpec spec = hosted.learner->Spec();
    sizes.emplace_back(spec.observation_size, spec.action_low.size());
  }
  // The fresh transitions, and which learners take each: bit i for the i-th of learners_ (a
  // service hosts one learner per registered learner kind, far fewer than 64).
  std::vector<std::pair<const msg::Transition*, uint64_t>> fresh;
  fresh.reserve(e.transitions().size());
  size_t refused = 0;
  for (const auto& t : e.transitions()) {
    uint64_t fits = 0;
    for (size_t i = 0; i < sizes.size() && i < 64; ++i) {
      if (Fits(t, sizes[i].first, sizes[i].second)) fits |= uint64_t{1} << i;
    }
    // (A service that hosts only hand-coded controllers takes any well-formed transition.)
    const bool fits_one = fits != 0 || (learners_.empty() && Fits(t, -1, 0));
    if (!fits_one) {
      ++refused;
      if (LogThisRefusal(++refused_transitions_)) {
        core::Logger("learner")->warn(
            "refusing transition of episode {} step {}: no hosted learner takes its sizes "
            "({} observation, {} action values) or it has NaN/inf values",
            t.episode_id(), t.step(), t.observation().size(), t.action().size());
      }
      continue;
    }
    if (!seen_transitions_.FirstTime(t.episode_id(), t.attempt(), t.step())) {
      ++duplicate_transitions_;
      continue;
    }
    fresh.emplace_back(&t, fits);
  }
  size_t index = 0;
  for (auto& [name, hosted] : learners_) {
    const size_t i = index++;
    try {
      bool updated = false;
      for (const auto& [t, fits] : fresh) {
        if (i >= 64 || (fits >> i & 1U) == 0) continue;
        updated = hosted.learner->Receive(ToStep(*t), e.replay_at_barrier(), now) || updated;
      }
      if (updated) ReleaseHeld(hosted);
    } catch (const std::exception& ex) {  // never across the DDS callback
      core::Logger("learner")->error("{}: {}", name, ex.what());
    }
  }
  transitions_ += e.transitions().size() - refused;  // (duplicates included)
  ++experience_batches_;
}

bool LearnerService::Fits(const msg::Transition& t, int observation_size, size_t action_size) {
  const bool sizes = observation_size < 0 ||  // any sizes, as long as they agree
                     (static_cast<int>(t.observation().size()) == observation_size &&
                      static_cast<int>(t.next_observation().size()) == observation_size &&
                      t.action().size() == action_size);
  const bool agree = t.observation().size() == t.next_observation().size();
  return sizes && agree && t.step() < kMaxEpisodeSteps && std::isfinite(t.reward()) &&
         AllFinite(t.observation()) && AllFinite(t.next_observation()) && AllFinite(t.action());
}

bool LearnerService::NextStepOf(EnvEpisode& episode, const PendingObservation& obs) {
  const msg::ObservationRow& row = obs.row;
  // A repeated or skipped step, or a row that claims another simulator than the episode's.
  if (!episode.rows.IsNext(row.step()) ||
      obs.simulator_id != episode.command.simulator_id()) {
    ++out_of_order_observations_;
    return false;
  }
  // An episode's rows come from one writer, the perception that sent its first.
  if (!episode.rows.FromItsWriter(obs.writer)) {
    ++foreign_observations_;
    return false;
  }
  episode.rows.Take(row.step(), obs.writer);
  episode.last_used = ++tick_;
  return true;
}

bool LearnerService::UsableFeatures(const msg::ObservationRow& row, int size) {
  if (static_cast<int>(row.features().size()) == size && AllFinite(row.features())) return true;
  if (LogThisRefusal(++refused_observations_)) {
    core::Logger("learner")->warn(
        "refusing observation of episode {} step {}: {} feature(s){}, the policy takes {}",
        row.episode_id(), row.step(), row.features().size(),
        AllFinite(row.features()) ? "" : " with NaN/inf", size);
  }
  return false;
}

void LearnerService::ReleaseHeld(Hosted& hosted) {
  // The envs held at the batch's end continue with the new version.
  std::vector<PendingObservation> held = std::move(hosted.held);
  hosted.held.clear();
  hosted.held_count = 0;
  if (!held.empty()) ActOn(held, /*taken_in=*/true);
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

void LearnerService::ActOn(std::vector<PendingObservation>& batch, bool taken_in) {
  // Group rows by policy so that each policy runs once over all its envs: a learner over every
  // env, a hand-coded controller per scenario it was calibrated for.
  std::map<std::string, std::vector<const PendingObservation*>> by_learner;
  std::map<std::string, std::vector<const PendingObservation*>> by_policy;
  std::map<std::string, learn::Policy*> policy_of;
  std::vector<PendingObservation> still_waiting;
  for (auto& pending : batch) {
    const msg::ObservationRow& obs = pending.row;
    auto c = commands_.find({obs.env_id(), obs.owner()});
    if (c == commands_.end() || c->second.command.episode_id() != obs.episode_id() ||
        c->second.command.attempt() != obs.attempt()) {
      still_waiting.push_back(std::move(pending));
      continue;
    }
    const msg::EpisodeCommand& command = c->second.command;
    auto hosted = learners_.find(obs.behaviour());
    if (hosted != learners_.end()) {
      if (taken_in || (UsableFeatures(obs, hosted->second.learner->ObservationSize()) &&
                       NextStepOf(c->second, pending))) {
        by_learner[obs.behaviour()].push_back(&pending);
      }
      continue;
    }
    const std::string key =
        obs.behaviour() + "\n" + command.scenario() + "\n" + command.scenario_yaml();
    try {
      learn::Policy& policy = PolicyFor(obs.behaviour(), key, command);
      if (!taken_in &&
          (!UsableFeatures(obs, policy.ObservationSize()) || !NextStepOf(c->second, pending))) {
        continue;
      }
      policy_of[key] = &policy;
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
  refused_routes_ += out.Refused();
  // Observations whose command has not arrived yet wait for it, a little while: a command comes
  // within milliseconds of its episode's first row, and rows that never meet theirs (another
  // run's, replayed from the topic's history to a restarted learner) must not pile up. Bounded
  // too. Appended, not assigned: ActOn also runs for released held rows while others wait.
  const double now = core::MonotonicSeconds();
  for (auto& o : still_waiting) {
    if (o.received_s == 0.0) o.received_s = now;
    if (now - o.received_s < kMaxWaitS) waiting_.push_back(std::move(o));
  }
  if (waiting_.size() > kMaxWaiting) {
    waiting_.erase(waiting_.begin(), waiting_.end() - static_cast<ptrdiff_t>(kMaxWaiting));
  }
}

void LearnerService::OnCommand(msg::EpisodeCommand&& command) {
  if (command.actor() != topics::kLearnerActor || behaviours_.count(command.behaviour()) == 0) {
    return;
  }
  if (command.scenario_yaml().size() > kMaxScenarioYamlBytes) {
    ++refused_commands_;
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const EnvOfRun key{command.env_id(), command.owner()};
  auto it = commands_.find(key);
  const bool same_episode =
      it != commands_.end() && it->second.command.episode_id() == command.episode_id();
  if (command.stop()) {  // the attempt it names acts no more
    if (same_episode && it->second.command.attempt() == command.attempt()) {
      it->second.rows.CloseAt(kMaxEpisodeSteps);
    }
    return;
  }
  if (!attempts_.Fresh(command.owner(), command.episode_id(), command.attempt())) {
    ++refused_commands_;  // an attempt its run has started already, or an older one
    return;
  }
  if (it == commands_.end()) {
    while (commands_.size() >= kMaxTrackedEnvs) core::EvictLeastRecentlyUsed(commands_);
    it = commands_.emplace(key, EnvEpisode{}).first;
  }
  it->second.command = std::move(command);
  it->second.rows = StepOrder();
  it->second.last_used = ++tick_;
  // Only a command makes a waiting row actionable, and only that command's rows: the others
  // stay where they are (a flood of rows nobody commands costs one pass per accepted command,
  // not one per batch received).
  std::vector<PendingObservation> batch;
  const double now = core::MonotonicSeconds();
  auto kept = waiting_.begin();
  for (auto& o : waiting_) {
    if (o.row.env_id() == key.first && o.row.owner() == key.second) {
      batch.push_back(std::move(o));
    } else if (now - o.received_s < kMaxWaitS) {
      *kept++ = std::move(o);
    }
  }
  waiting_.erase(kept, waiting_.end());
  if (!batch.empty()) ActOn(batch);
}

void LearnerService::OnObservations(std::vector<msg::ObservationBatch>&& batches,
                                    const std::vector<transport::WriterId>& writers) {
  std::vector<PendingObservation> mine;
  {
    std::vector<PendingObservation> rows;
    for (size_t i = 0; i < batches.size(); ++i) {
      if (batches[i].rows().size() > kMaxRowsPerBatch) {  // more rows than any run sends at once
        ++refused_batches_;
        continue;
      }
      AppendRowsToAnswer(batches[i], rows, writers[i]);
    }
    mine.reserve(rows.size());
    for (auto& r : rows) {
      if (behaviours_.count(r.row.behaviour()) != 0) mine.push_back(std::move(r));
    }
  }
  if (mine.empty()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    ActOn(mine);
  } catch (const std::exception& e) {  // never across the DDS callback
    core::Logger("learner")->error("acting failed: {}", e.what());
  }
}

bool LearnerService::Restartable() const {
  return actions_ == 0 && batches_ == 0 && transitions_ == 0 && experience_batches_ == 0 &&
         checkpoint_requests_ == 0;
}

Counters LearnerService::CountersNow() const {
  Counters counters{{"actions", static_cast<double>(actions_.load())},
                    {"batches", static_cast<double>(batches_.load())},
                    {"transitions_received", static_cast<double>(transitions_.load())},
                    {"experience_batches", static_cast<double>(experience_batches_.load())},
                    {"duplicate_transitions", static_cast<double>(duplicate_transitions_.load())},
                    {"refused_commands", static_cast<double>(refused_commands_.load())},
                    {"out_of_order_observations",
                     static_cast<double>(out_of_order_observations_.load())},
                    {"foreign_observations", static_cast<double>(foreign_observations_.load())},
                    {"refused_observations", static_cast<double>(refused_observations_.load())},
                    {"refused_batches", static_cast<double>(refused_batches_.load())},
                    {"refused_transitions", static_cast<double>(refused_transitions_.load())},
                    {"refused_routes", static_cast<double>(refused_routes_.load())}};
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
