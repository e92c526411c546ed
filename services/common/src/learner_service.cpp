#include "pursuit/services/learner_service.hpp"

#include <cmath>

#include "pursuit/core/logging.hpp"
#include "pursuit/learn/policy_registry.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

using transport::Purpose;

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
                         [this](msg::Experience&& e) {
                           std::lock_guard<std::mutex> lock(seen_mutex_);
                           for (const auto& t : e.transitions()) {
                             if (!seen_transitions_.emplace(t.episode_id(), t.attempt(), t.step())
                                      .second) {
                               ++duplicate_transitions_;
                             }
                           }
                           transitions_ += e.transitions().size();
                           ++experience_batches_;
                         }),
      status_(participant, ServiceIdentity{id_, "learner", 0}, [this] { return CountersNow(); }) {
  const auto& names = options.behaviours.empty() ? learn::BuiltInPolicies() : options.behaviours;
  for (const auto& b : names) {
    learn::MakePolicy(b, {});  // throws UsageError for an unknown name, before we go live
    behaviours_.insert(b);
  }
}

Counters LearnerService::CountersNow() const {
  return {{"actions", static_cast<double>(actions_.load())},
          {"batches", static_cast<double>(batches_.load())},
          {"transitions_received", static_cast<double>(transitions_.load())},
          {"experience_batches", static_cast<double>(experience_batches_.load())},
          {"duplicate_transitions", static_cast<double>(duplicate_transitions_.load())}};
}

learn::Policy& LearnerService::PolicyFor(const std::string& behaviour,
                                         const std::string& calibration_key,
                                         const msg::EpisodeCommand& command) {
  const std::string key = behaviour + "\n" + calibration_key;
  auto it = policies_.find(key);
  if (it == policies_.end()) {
    const auto scenario =
        BuildHeadScenario(command.scenario(), command.scenario_yaml(), "episode command");
    it = policies_.emplace(key, learn::MakePolicy(behaviour, HeadPolicyOptions(scenario))).first;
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
    try {
      group_policy[key] = &PolicyFor(obs.behaviour(), key, c->second);
      groups[key].push_back(&obs);
    } catch (const std::exception& e) {
      core::Logger("learner")->error("episode {}: {}", obs.episode_id(), e.what());
    }
  }
  for (auto& [key, rows] : groups) {
    learn::Policy& policy = *group_policy[key];
    learn::Matrix input(static_cast<Eigen::Index>(rows.size()), policy.ObservationSize());
    for (size_t i = 0; i < rows.size(); ++i) {
      const auto& f = rows[i]->features();
      for (int j = 0; j < policy.ObservationSize(); ++j) {
        input(static_cast<Eigen::Index>(i), j) =
            j < static_cast<int>(f.size()) ? f[static_cast<size_t>(j)] : 0.0;
      }
    }
    const learn::Matrix out = policy.Act(input);
    ++batches_;
    for (size_t i = 0; i < rows.size(); ++i) {
      const msg::Observation& obs = *rows[i];
      msg::Action a;
      a.env_id(obs.env_id());
      a.episode_id(obs.episode_id());
      a.attempt(obs.attempt());
      a.step(obs.step());
      a.behaviour(obs.behaviour());
      a.policy_version(policy.Version());
      a.frame_publish_ns(obs.frame_publish_ns());
      std::vector<float> values(static_cast<size_t>(out.cols()));
      for (Eigen::Index j = 0; j < out.cols(); ++j) {
        values[static_cast<size_t>(j)] = static_cast<float>(out(static_cast<Eigen::Index>(i), j));
      }
      a.values(std::move(values));
      actions_out_.Write(a);
      ++actions_;
    }
  }
  // Observations whose command has not arrived yet wait for it (bounded: stale ones of other
  // runs must not pile up).
  constexpr size_t kMaxWaiting = 4096;
  if (still_waiting.size() > kMaxWaiting) {
    still_waiting.erase(still_waiting.begin(),
                        still_waiting.end() - static_cast<ptrdiff_t>(kMaxWaiting));
  }
  waiting_ = std::move(still_waiting);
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
