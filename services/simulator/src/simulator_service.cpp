#include "pursuit/services/simulator_service.hpp"

#include <cmath>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

using transport::Purpose;

SimulatorService::SimulatorService(transport::Participant& participant, SimulatorOptions options)
    : id_(options.service_id.empty() ? MakeServiceId("simulator") : options.service_id),
      options_(options),
      slots_(static_cast<size_t>(options.slots)),
      frames_(participant, topics::kSensorFrame, Purpose::kControl),
      rewards_(participant, topics::kReward, Purpose::kControl),
      commands_(participant, topics::kEpisodeCommand, Purpose::kControl,
                [this](msg::EpisodeCommand&& c) {
                  if (c.simulator_id() != id_) return;
                  std::lock_guard<std::mutex> lock(mutex_);
                  OnCommand(c);
                }),
      actions_(participant, topics::kAction, Purpose::kControl,
               [this](msg::Action&& a) {
                 // Latency is taken on arrival, before any queueing inside this service.
                 if (a.frame_publish_ns() > 0) {
                   latency_.Add(static_cast<double>(core::MonotonicNanos() - a.frame_publish_ns()) /
                                1e3);
                 }
                 std::lock_guard<std::mutex> lock(mutex_);
                 try {
                   OnAction(a);
                 } catch (const std::exception& e) {  // never across the DDS callback
                   core::Logger("simulator")->error("action for env {}: {}", a.env_id(), e.what());
                 }
               }),
      status_(participant, ServiceIdentity{id_, "simulator", static_cast<uint32_t>(options.slots)},
              [this] { return CountersNow(); }) {}

Counters SimulatorService::CountersNow() const {
  return {{"steps", static_cast<double>(steps_.load())},
          {"episodes", static_cast<double>(episodes_.load())},
          {"rejected_actions", static_cast<double>(rejected_actions_.load())},
          {"stale_actions", static_cast<double>(stale_actions_.load())},
          {"failed_commands", static_cast<double>(failed_commands_.load())},
          {"latency_p50_us", latency_.Percentile(0.5)},
          {"latency_p99_us", latency_.Percentile(0.99)}};
}

void SimulatorService::Run() {
  auto log = core::Logger("simulator");
  log->info("{} serving {} slots", id_, options_.slots);
  WaitForStop();
  status_.PublishNow("stopping");
}

void SimulatorService::OnCommand(const msg::EpisodeCommand& command) {
  auto log = core::Logger("simulator");
  if (command.slot() >= slots_.size()) {
    ++failed_commands_;
    log->error("episode command for slot {} but this simulator has {} slots", command.slot(),
               slots_.size());
    return;
  }
  Slot& slot = slots_[command.slot()];
  if (command.stop()) {
    slot.active = false;
    return;
  }
  const std::string key = command.scenario() + "\n" + command.scenario_yaml();
  if (!slot.env || slot.env_key != key) {
    try {
      // The world the scenario asks for, with its overrides; throws for bad overrides.
      const robots::Robot& robot = robots::Robots().ForScenario(command.scenario());
      slot.env = robot
                     .Build(command.scenario(), command.scenario_yaml(),
                            "scenario overrides of " + command.scenario())
                     ->MakeEnv();
      slot.env_key = key;
      slot.robot = robot.Name();
    } catch (const std::exception& e) {
      ++failed_commands_;
      slot.active = false;
      slot.env.reset();
      log->error("episode {}: cannot build scenario: {}", command.episode_id(), e.what());
      // The episode ends at once with an error status so its owner does not wait.
      Slot failed;
      failed.env_id = command.env_id();
      failed.episode_id = command.episode_id();
      failed.attempt = command.attempt();
      PublishReward(failed, 0, sim::StepOutcome{}, 2, std::string("scenario: ") + e.what());
      return;
    }
  }
  slot.active = true;
  slot.env_id = command.env_id();
  slot.episode_id = command.episode_id();
  slot.attempt = command.attempt();
  slot.behaviour = command.behaviour();
  slot.actor = command.actor();
  slot.env->Reset(command.seed());
  ++episodes_;
  PublishFrame(slot, false);
}

void SimulatorService::OnAction(const msg::Action& action) {
  Slot* slot = nullptr;
  for (auto& s : slots_) {
    if (s.active && s.env_id == action.env_id()) slot = &s;
  }
  if (slot == nullptr) return;  // another simulator's env
  if (slot->episode_id != action.episode_id() ||
      slot->attempt != action.attempt() ||
      static_cast<int>(action.step()) != slot->env->Reading().step) {
    ++stale_actions_;
    return;
  }
  const auto& values = action.values();
  bool finite = true;
  for (float v : values) finite = finite && std::isfinite(v);
  if (static_cast<int>(values.size()) != slot->env->ActionSize() || !finite) {
    ++rejected_actions_;
    const std::string detail =
        "action rejected: expected " + std::to_string(slot->env->ActionSize()) +
        " finite value(s), got " + std::to_string(values.size()) + (finite ? "" : " with NaN/inf");
    core::Logger("simulator")
        ->warn("episode {} step {} ({}): {}", slot->episode_id, action.step(), action.behaviour(),
               detail);
    PublishReward(*slot, action.step(), sim::StepOutcome{}, 1, detail);
    slot->active = false;
    return;
  }
  const std::vector<double> a(values.begin(), values.end());
  const sim::StepOutcome outcome = slot->env->Step(a);
  ++steps_;
  PublishReward(*slot, action.step(), outcome, 0, "");
  const bool done = outcome.terminated || outcome.truncated;
  PublishFrame(*slot, done);
  if (done) slot->active = false;
}

void SimulatorService::PublishFrame(Slot& slot, bool terminal) {
  msg::SensorFrame frame;
  frame.env_id(slot.env_id);
  frame.episode_id(slot.episode_id);
  frame.attempt(slot.attempt);
  frame.step(static_cast<uint32_t>(slot.env->Reading().step));
  frame.behaviour(slot.behaviour);
  frame.actor(slot.actor);
  frame.robot(slot.robot);
  frame.terminal(terminal);
  FillSensorFrame(slot.env->Reading(), frame);
  frame.publish_ns(core::MonotonicNanos());
  frames_.Write(frame);
}

void SimulatorService::PublishReward(const Slot& slot, uint32_t step,
                                     const sim::StepOutcome& outcome, uint32_t status,
                                     const std::string& detail) {
  msg::Reward r;
  r.env_id(slot.env_id);
  r.episode_id(slot.episode_id);
  r.attempt(slot.attempt);
  r.step(step);
  r.reward(outcome.reward);
  r.terms(ToMsg(outcome.terms));
  r.terminated(outcome.terminated);
  r.truncated(outcome.truncated);
  r.success(outcome.success);
  r.status(status);
  r.status_detail(detail);
  if (status == 0 && slot.env) r.ground_truth(ToMsg(slot.env->GroundTruth()));
  rewards_.Write(r);
}

}  // namespace pursuit::services
