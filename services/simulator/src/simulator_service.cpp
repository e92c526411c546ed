#include "pursuit/services/simulator_service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/sample_limits.hpp"
#include "pursuit/services/topics.hpp"
#include "pursuit/sim/ode_handles.hpp"

namespace pursuit::services {

using transport::Purpose;

SimulatorService::SimulatorService(transport::Participant& participant, SimulatorOptions options)
    : id_(options.service_id.empty() ? MakeServiceId("simulator") : options.service_id),
      options_(options),
      slots_(static_cast<size_t>(options.slots)),
      lanes_(static_cast<size_t>(std::clamp(options.lanes, 1, options.slots))),
      // Also in a partition named after the simulator, so that a perception can serve some
      // simulators only (perception_service.hpp, --simulators).
      sensors_(participant, topics::kSensorBatch, Purpose::kBatch, {"", id_}),
      commands_(participant, topics::kEpisodeCommand, Purpose::kControl,
                [this](std::vector<msg::EpisodeCommand>&& c) { OnCommands(std::move(c)); }),
      actions_(participant, topics::ActionTopic(id_), Purpose::kRouted,
               [this](std::vector<msg::ActionBatch>&& b, std::vector<transport::WriterId>&& w) {
                 OnActions(std::move(b), w);
               }),
      status_(participant, ServiceIdentity{id_, "simulator", static_cast<uint32_t>(options.slots)},
              [this] { return CountersNow(); }),
      stepping_(std::min(options.slots, std::max(1, options.stepping_threads))) {
  // Slots are dealt into the lanes in turn, so that each lane has as many as the others or one
  // fewer.
  for (size_t i = 0; i < slots_.size(); ++i) slots_[i].lane = i % lanes_.size();
  for (auto& lane : lanes_) {
    lane.pending.simulator_id(id_);
    for (auto& b : lane.sent) b.simulator_id(id_);
  }
}

Counters SimulatorService::CountersNow() const {
  return {{"steps", static_cast<double>(steps_.load())},
          {"episodes", static_cast<double>(episodes_.load())},
          {"batches", static_cast<double>(batches_.load())},
          {"resent_rows", static_cast<double>(resent_rows_.load())},
          {"held_rows", static_cast<double>(held_rows_.load())},
          {"rejected_actions", static_cast<double>(rejected_actions_.load())},
          {"stale_actions", static_cast<double>(stale_actions_.load())},
          {"foreign_actions", static_cast<double>(foreign_actions_.load())},
          {"failed_commands", static_cast<double>(failed_commands_.load())},
          {"refused_commands", static_cast<double>(refused_commands_.load())},
          {"refused_action_batches", static_cast<double>(refused_action_batches_.load())},
          {"latency_p50_us", latency_.Percentile(0.5)},
          {"latency_p99_us", latency_.Percentile(0.99)}};
}

void SimulatorService::Run() {
  core::Logger("simulator")
      ->info("{} serving {} slots in {} lane(s), stepped on {} thread(s)", id_, options_.slots,
             lanes_.size(), stepping_.Threads());
  while (!StopRequested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::lock_guard<std::mutex> lock(mutex_);
    // Rows of reset slots held for a step of their lane's others that did not come in time.
    for (size_t l = 0; l < lanes_.size(); ++l) {
      if (!lanes_[l].pending.rows().empty() &&
          core::MonotonicSeconds() - lanes_[l].pending_since_s >= kResetHoldS) {
        held_rows_ += lanes_[l].pending.rows().size();
        Publish(l);
      }
    }
    ResendAwaitedRowsToNewReaders(core::MonotonicSeconds());
  }
  status_.PublishNow("stopping");
}

bool SimulatorService::AnySlotAwaitsAction() const {
  for (size_t l = 0; l < lanes_.size(); ++l) {
    if (AnySlotAwaitsAction(l)) return true;
  }
  return false;
}

bool SimulatorService::AnySlotAwaitsAction(size_t lane) const {
  // A slot whose row is still queued does not count: until 2026-12-24 it did, so a reset slot
  // counted as awaiting its own unpublished row, and when every slot of a simulator started an
  // episode at once (lock-step episodes of one length end together) their first rows waited
  // kResetHoldS for a step that could not come.
  for (const auto& s : slots_) {
    if (s.lane == lane && s.active && s.awaiting_action && !s.queued) return true;
  }
  return false;
}

void SimulatorService::OnCommands(std::vector<msg::EpisodeCommand>&& commands) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& c : commands) {
    if (c.simulator_id() != id_) continue;
    try {
      OnCommand(c);
    } catch (const std::exception& e) {  // never across the DDS callback
      core::Logger("simulator")->error("command for env {}: {}", c.env_id(), e.what());
    }
  }
  // A new episode joins the step of its lane's slots that wait for actions; alone, it goes now.
  for (size_t l = 0; l < lanes_.size(); ++l) {
    if (!AnySlotAwaitsAction(l)) Publish(l);
  }
}

void SimulatorService::OnCommand(const msg::EpisodeCommand& command) {
  auto log = core::Logger("simulator");
  if (command.slot() >= slots_.size()) {
    if (LogThisRefusal(++failed_commands_)) {
      log->error("episode command for slot {} but this simulator has {} slots", command.slot(),
                 slots_.size());
    }
    return;
  }
  Slot& slot = slots_[command.slot()];
  if (command.stop()) {  // only the attempt it names, of its own run: the slot may run another
    if (slot.episode_id == command.episode_id() && slot.attempt == command.attempt() &&
        slot.owner == command.owner()) {
      slot.active = false;
      slot.awaiting_action = false;
    }
    return;
  }
  std::string why;
  if (command.scenario_yaml().size() > kMaxScenarioYamlBytes) {
    why = "its scenario overrides are " + std::to_string(command.scenario_yaml().size()) +
          " bytes; at most " + std::to_string(kMaxScenarioYamlBytes) + " are accepted";
  }
  if (!why.empty() || !MayStart(slot, command, why)) {
    if (LogThisRefusal(++refused_commands_)) {
      log->warn("refusing episode {} attempt {} of {} in slot {}: {}", command.episode_id(),
                command.attempt(), command.owner(), command.slot(), why);
    }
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
      slot.active = false;
      slot.awaiting_action = false;
      slot.env.reset();
      if (LogThisRefusal(++failed_commands_)) {
        log->error("episode {}: cannot build scenario: {}", command.episode_id(), e.what());
      }
      // The episode ends at once with an error status so its owner does not wait.
      Slot failed;
      failed.lane = slot.lane;
      failed.env_id = command.env_id();
      failed.episode_id = command.episode_id();
      failed.attempt = command.attempt();
      failed.behaviour = command.behaviour();
      failed.actor = command.actor();
      failed.owner = command.owner();
      QueueFailure(failed, FailedStep(0, 2, std::string("scenario: ") + e.what()));
      return;
    }
  }
  slot.active = true;
  slot.actor_writer = 0;
  slot.last_activity_s = core::MonotonicSeconds();
  slot.env_id = command.env_id();
  slot.episode_id = command.episode_id();
  slot.attempt = command.attempt();
  slot.behaviour = command.behaviour();
  slot.actor = command.actor();
  slot.owner = command.owner();
  slot.record_image = command.record_image();
  try {
    slot.env->Reset(command.seed());
  } catch (const std::exception& e) {  // e.g. a world that cannot start this episode
    ++failed_commands_;
    log->error("episode {}: cannot start it: {}", command.episode_id(), e.what());
    QueueFailure(slot, FailedStep(0, 2, std::string("scenario: ") + e.what()));
    return;
  }
  ++episodes_;
  QueueRow(slot, false, msg::StepResult{});
}

bool SimulatorService::MayStart(const Slot& slot, const msg::EpisodeCommand& command,
                                std::string& why) {
  if (slot.active && command.owner() != slot.owner) {
    // Another run's: only once the slot's own run has left it (its episode silent for a while).
    const double silent = core::MonotonicSeconds() - slot.last_activity_s;
    if (silent < kBusySlotGraceS) {
      why = "the slot is running episode " + std::to_string(slot.episode_id) + " of " + slot.owner;
      return false;
    }
  }
  // A run sends each attempt once, in order: an attempt started before, or an older one, comes
  // from nobody's run.
  if (!attempts_.Fresh(command.owner(), command.episode_id(), command.attempt())) {
    why = "attempt " + std::to_string(command.attempt()) + " of that episode is stale";
    return false;
  }
  return true;
}

void SimulatorService::OnActions(std::vector<msg::ActionBatch>&& batches,
                                 const std::vector<transport::WriterId>& writers) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<SlotStep> steps;
  for (size_t i = 0; i < batches.size(); ++i) {
    const msg::ActionBatch& batch = batches[i];
    // A step has at most one action per slot.
    if (batch.rows().size() > slots_.size()) {
      ++refused_action_batches_;
      continue;
    }
    // Latency is taken on arrival, before any queueing inside this service.
    if (batch.frame_publish_ns() > 0) {
      latency_.Add(static_cast<double>(core::MonotonicNanos() - batch.frame_publish_ns()) / 1e3);
    }
    for (const auto& row : batch.rows()) {
      Slot* slot = nullptr;
      try {
        slot = Accept(row, writers[i]);
      } catch (const std::exception& e) {  // never across the DDS callback
        core::Logger("simulator")->error("action for env {}: {}", row.env_id(), e.what());
      }
      if (slot != nullptr) {
        SlotStep& step = steps.emplace_back();
        step.slot = slot;
        step.step = row.step();
        step.policy_version = row.policy_version();
        step.action.assign(row.values().begin(), row.values().end());
      }
    }
  }
  // The slots' worlds are independent: they step at once on the stepping threads, and their rows
  // are queued afterwards in the order their actions came, as on one thread.
  stepping_.Run(steps.size(), [&steps](size_t k) {
    SlotStep& s = steps[k];
    try {
      sim::ode::EnsureInitialised();  // ODE's data for this thread, once per thread
      s.outcome = s.slot->env->Step(s.action);
      s.stepped = true;
    } catch (const std::exception& e) {  // never across the DDS callback, nor a helper thread
      s.error = e.what();
    }
  });
  for (SlotStep& s : steps) {
    if (!s.stepped) {
      core::Logger("simulator")->error("action for env {}: {}", s.slot->env_id, s.error);
      continue;
    }
    ++steps_;
    msg::StepResult result = ToMsg(s.step, s.action, s.policy_version, s.outcome);
    result.ground_truth(ToMsg(s.slot->env->GroundTruth()));
    const bool done = s.outcome.terminated || s.outcome.truncated;
    QueueRow(*s.slot, done, std::move(result));
    if (done) s.slot->active = false;
  }
  for (size_t l = 0; l < lanes_.size(); ++l) Publish(l);
}

SimulatorService::Slot* SimulatorService::Accept(const msg::ActionRow& action,
                                                 transport::WriterId writer) {
  Slot* slot = nullptr;
  for (auto& s : slots_) {
    if (s.active && s.env_id == action.env_id()) slot = &s;
  }
  if (slot == nullptr || slot->episode_id != action.episode_id() ||
      slot->attempt != action.attempt() || !slot->awaiting_action ||
      static_cast<int>(action.step()) != slot->env->Reading().step) {
    ++stale_actions_;  // an old attempt's, a repeated one, or one for a slot reset since
    return nullptr;
  }
  // An attempt's actions come from one writer, its actor's: the one that sent its first.
  if (slot->actor_writer != 0 && slot->actor_writer != writer) {
    ++foreign_actions_;
    return nullptr;
  }
  slot->actor_writer = writer;
  slot->awaiting_action = false;
  slot->last_activity_s = core::MonotonicSeconds();
  const auto& values = action.values();
  bool finite = true;
  for (float v : values) finite = finite && std::isfinite(v);
  if (static_cast<int>(values.size()) != slot->env->ActionSize() || !finite) {
    ++rejected_actions_;
    const std::string detail =
        "action rejected: expected " + std::to_string(slot->env->ActionSize()) +
        " finite value(s), got " + std::to_string(values.size()) + (finite ? "" : " with NaN/inf");
    core::Logger("simulator")
        ->warn("episode {} step {} ({}): {}", slot->episode_id, action.step(), slot->behaviour,
               detail);
    QueueFailure(*slot, FailedStep(action.step(), 1, detail));
    slot->active = false;
    return nullptr;
  }
  return slot;
}

void SimulatorService::QueueRow(Slot& slot, bool terminal, msg::StepResult result) {
  Lane& lane = lanes_[slot.lane];
  if (lane.pending.rows().empty()) lane.pending_since_s = core::MonotonicSeconds();
  msg::SensorRow& row = lane.pending.rows().emplace_back();
  row.env_id(slot.env_id);
  row.episode_id(slot.episode_id);
  row.attempt(slot.attempt);
  row.step(static_cast<uint32_t>(slot.env->Reading().step));
  row.behaviour(slot.behaviour);
  row.actor(slot.actor);
  row.owner(slot.owner);
  row.robot(slot.robot);
  row.terminal(terminal);
  row.record_image(slot.record_image);
  FillSensorRow(slot.env->Reading(), row);
  row.result(std::move(result));
  slot.awaiting_action = !terminal;
  slot.queued = true;
}

void SimulatorService::QueueFailure(const Slot& slot, msg::StepResult result) {
  Lane& lane = lanes_[slot.lane];
  if (lane.pending.rows().empty()) lane.pending_since_s = core::MonotonicSeconds();
  msg::SensorRow& row = lane.pending.rows().emplace_back();
  row.env_id(slot.env_id);
  row.episode_id(slot.episode_id);
  row.attempt(slot.attempt);
  row.step(result.step() + 1);
  row.behaviour(slot.behaviour);
  row.actor(slot.actor);
  row.owner(slot.owner);
  row.has_frame(false);
  row.terminal(true);
  row.result(std::move(result));
}

void SimulatorService::WaitForAFrameReader() {
  if (waited_for_a_frame_reader_) return;
  waited_for_a_frame_reader_ = true;  // once: with no perception on the domain, no wait helps
  // Frames are volatile: a batch written before perception's reader has matched this writer is
  // lost to it, no action comes, and the episode waits out its 15 s lease. The runner can only see
  // its own command writer's matches, so the simulator waits for its own. In 52 runs of
  // pursuit_pipeline_bench --episodes 8 (2 x 2) without this wait, 2 had episodes wait out their
  // lease and 10 lost an attempt's first rows on the way to the runner; in 52 with it, none.
  const double until = core::MonotonicSeconds() + 2.0;
  while (sensors_.MatchedReaders() == 0 && core::MonotonicSeconds() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // Matching is not symmetric in time: the reader may take the match a little after this writer.
  if (sensors_.MatchedReaders() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

void SimulatorService::Publish(size_t l) {
  Lane& lane = lanes_[l];
  if (lane.pending.rows().empty()) return;
  WaitForAFrameReader();
  lane.pending.publish_ns(core::MonotonicNanos());
  matches_at_last_write_ = sensors_.Matches();
  sensors_.Write(lane.pending);
  ++batches_;
  for (auto& s : slots_) {
    if (s.lane == l) s.queued = false;
  }
  std::swap(lane.pending, lane.sent[lane.next_sent++ % lane.sent.size()]);
  lane.pending.rows().clear();
}

void SimulatorService::ResendAwaitedRowsToNewReaders(double now) {
  if (batches_ == 0) return;  // the first batch waits for a reader (WaitForAFrameReader)
  if (resend_at_s_ == 0.0) {
    if (sensors_.Matches() > matches_at_last_write_ && AnySlotAwaitsAction()) {
      resend_at_s_ = now + kResendAfterMatchS;
    }
    return;
  }
  if (now < resend_at_s_) return;
  resend_at_s_ = 0.0;
  matches_at_last_write_ = sensors_.Matches();
  msg::SensorBatch again;
  again.simulator_id(id_);
  for (const auto& s : slots_) {
    if (!s.active || !s.awaiting_action) continue;
    const msg::SensorRow* newest = nullptr;
    const Lane& lane = lanes_[s.lane];
    for (size_t back = 1; back <= std::min(lane.next_sent, lane.sent.size()) && newest == nullptr;
         ++back) {
      for (const auto& row : lane.sent[(lane.next_sent - back) % lane.sent.size()].rows()) {
        if (row.env_id() == s.env_id && row.episode_id() == s.episode_id &&
            row.attempt() == s.attempt && static_cast<int>(row.step()) == s.env->Reading().step) {
          newest = &row;
        }
      }
    }
    if (newest != nullptr) again.rows().push_back(*newest);
  }
  if (again.rows().empty()) return;
  core::Logger("simulator")
      ->info("a frame reader matched after the last batch: sending its {} awaited row(s) again",
             again.rows().size());
  again.publish_ns(core::MonotonicNanos());
  sensors_.Write(again);
  ++batches_;
  resent_rows_ += again.rows().size();
}

}  // namespace pursuit::services
