#pragma once
// Simulator service: runs `slots` environments and publishes one SensorBatch per step for all of
// them (DESIGN.md §4). An EpisodeCommand addressed to one of its slots resets that slot's env;
// each ActionBatch (on this simulator's own topic) advances every slot it has a row for by one
// control step. Every row that follows a step carries that step's reward and executed action; the
// last row of an episode is marked terminal. Invalid actions (wrong size, NaN, infinite) are
// rejected and counted, and end their episode with an error status; the service keeps running.
// Samples from other peers are checked too (sample_limits.hpp): an action for no step a slot
// awaits, an action batch with more rows than slots, and a command for a slot another run is
// using (or for an attempt the slot has run) are refused and counted, and so is an action of
// another writer than the one that sent its attempt's first action.
//
// Lock-step is kept on purpose: a slot reset while others wait for their actions joins the batch
// that those actions produce (after at most kResetHoldS), so the number of samples per step does
// not grow with the number of slots whose episodes started at different times.
//
// Lanes: with `lanes` > 1 the slots are dealt into that many lanes, each stepped in lock-step
// and published as a SensorBatch of its own. The lanes do not wait for one another, so one lane
// steps while another's actions are on their way (EnvPool's and Sample Factory's way of hiding
// a round trip); each lane costs a batch per step. 1 (the default) is one batch of all slots.
#include <array>
#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <mutex>
#include <vector>

#include "pursuit/core/work_sharing.hpp"
#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/services/attempt_history.hpp"
#include "pursuit/services/latency_recorder.hpp"
#include "pursuit/services/service.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/sim/env.hpp"

namespace pursuit::services {

struct SimulatorOptions {
  std::string service_id;  // empty: derived from kind, host and pid
  int slots = 2;
  // Threads that step the slots of one action batch, the DDS thread included (1: all on it).
  int stepping_threads = 1;
  // Lanes the slots are dealt into (at most one per slot; see above).
  int lanes = 1;
};

class SimulatorService final : public Service {
 public:
  SimulatorService(transport::Participant& participant, SimulatorOptions options);
  void Run() override;
  const std::string& Id() const { return id_; }

  // Longest a reset slot's first row waits for the other slots' step (seconds).
  static constexpr double kResetHoldS = 0.02;
  // How long after a frame reader matched the awaited rows are sent again (a reader may take the
  // match a little after this writer, and a row written in between is lost to it).
  static constexpr double kResendAfterMatchS = 0.25;

 private:
  struct Slot {
    bool active = false;
    uint32_t env_id = 0;
    uint64_t episode_id = 0;
    uint32_t attempt = 0;
    std::string behaviour;
    std::string actor;
    std::string owner;
    std::string env_key;  // scenario + overrides the env was built for
    std::unique_ptr<sim::Env> env;
    std::string robot;  // "head" or "snake", sent with every frame
    bool record_image = false;
    bool awaiting_action = false;  // its last row asked for an action
    bool queued = false;           // that row waits in its lane's pending batch, unpublished
    double last_activity_s = 0.0;  // when it last started an episode or took an action
    transport::WriterId actor_writer = 0;  // who sent the attempt's first action (0: none yet)
    size_t lane = 0;  // the lane it steps and publishes in
  };
  // A lane's rows to publish, and its batches published last, newest at
  // sent[(next_sent - 1) % size], swapped with pending rather than copied: a slot's awaited row is
  // in one of them (a reset slot's row may go in a batch of its own).
  struct Lane {
    msg::SensorBatch pending;
    double pending_since_s = 0.0;  // when its oldest queued row was queued
    std::array<msg::SensorBatch, 4> sent;
    size_t next_sent = 0;
  };

  void OnCommands(std::vector<msg::EpisodeCommand>&& commands);
  void OnCommand(const msg::EpisodeCommand& command);
  // Whether `command` may start its episode in `slot` (false: `why`).
  bool MayStart(const Slot& slot, const msg::EpisodeCommand& command, std::string& why);
  void OnActions(std::vector<msg::ActionBatch>&& batches,
                 const std::vector<transport::WriterId>& writers);
  // The slot an action is for, once it is checked (nullptr: refused and counted; a rejected
  // action ends its episode with an error row).
  Slot* Accept(const msg::ActionRow& action, transport::WriterId writer);
  // One slot's step of an action batch, stepped on any of the stepping threads.
  struct SlotStep {
    Slot* slot = nullptr;
    uint32_t step = 0;
    uint32_t policy_version = 0;
    std::vector<double> action;
    sim::StepOutcome outcome;
    bool stepped = false;
    std::string error;  // what Step threw, when it did
  };
  // Queues the slot's current reading (and the result of the step that led to it) for the next
  // batch; a row without a reading for an episode that ended in an error.
  void QueueRow(Slot& slot, bool terminal, msg::StepResult result);
  void QueueFailure(const Slot& slot, msg::StepResult result);
  // Publishes the lane's queued rows as one SensorBatch (nothing when none are queued).
  void Publish(size_t lane);
  // Before the first batch only: waits (up to 2 s) until a frame reader (perception) has matched.
  void WaitForAFrameReader();
  // A perception that matched after the last batch (one started, or made again on a new
  // participant, since) may never have had the rows whose actions the slots await: without them
  // each of those episodes would wait out its lease. Sends those rows again, once per new match;
  // a perception that had them drops the repeat.
  void ResendAwaitedRowsToNewReaders(double now);
  // Whether a slot (of the lane) awaits the action for a row it has published: its step will
  // publish a batch soon, which a reset slot's first row may join.
  bool AnySlotAwaitsAction() const;
  bool AnySlotAwaitsAction(size_t lane) const;
  Counters CountersNow() const;

  std::string id_;
  SimulatorOptions options_;
  std::vector<Slot> slots_;
  AttemptHistory attempts_;  // what commands started, to refuse stale attempts
  std::mutex mutex_;  // slots_ and lanes_ are touched by the callbacks and Run()
  std::vector<Lane> lanes_;
  uint64_t matches_at_last_write_ = 0;  // sensors_.Matches() when the last batch was written
  double resend_at_s_ = 0.0;  // when to send the awaited rows again (0: nothing to send)
  bool waited_for_a_frame_reader_ = false;
  LatencyRecorder latency_;
  std::atomic<uint64_t> steps_{0};
  std::atomic<uint64_t> episodes_{0};
  std::atomic<uint64_t> rejected_actions_{0};
  std::atomic<uint64_t> stale_actions_{0};
  std::atomic<uint64_t> foreign_actions_{0};
  std::atomic<uint64_t> failed_commands_{0};
  std::atomic<uint64_t> refused_commands_{0};
  std::atomic<uint64_t> refused_action_batches_{0};
  std::atomic<uint64_t> batches_{0};
  std::atomic<uint64_t> resent_rows_{0};
  std::atomic<uint64_t> held_rows_{0};  // rows sent once kResetHoldS was over, not with a step
  transport::Writer<msg::SensorBatchPubSubType> sensors_;
  transport::Reader<msg::EpisodeCommandPubSubType> commands_;
  transport::Reader<msg::ActionBatchPubSubType> actions_;
  StatusPublisher status_;
  core::WorkSharing stepping_;  // last: its threads stop before anything they may touch goes
};

}  // namespace pursuit::services
