#pragma once
// Simulator service: runs `slots` environments in lock-step. An EpisodeCommand addressed to one
// of its slots resets that slot's env and publishes frame 0; each Action for the step the slot
// waits on advances it one control step and publishes the Reward of that action and the next
// SensorFrame (the last one marked terminal). Invalid actions (wrong size, NaN, infinite) are
// rejected and counted, and end their episode with an error status; the service keeps running.
// Work runs in the DDS callbacks that deliver commands and actions (no extra thread hand-off).

#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <mutex>
#include <vector>

#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/services/latency_recorder.hpp"
#include "pursuit/services/service.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/sim/env.hpp"

namespace pursuit::services {

struct SimulatorOptions {
  std::string service_id;  // empty: derived from kind, host and pid
  int slots = 2;
};

class SimulatorService final : public Service {
 public:
  SimulatorService(transport::Participant& participant, SimulatorOptions options);
  void Run() override;
  const std::string& Id() const { return id_; }

 private:
  struct Slot {
    bool active = false;
    uint32_t env_id = 0;
    uint64_t episode_id = 0;
    uint32_t attempt = 0;
    std::string behaviour;
    std::string actor;
    std::string env_key;  // scenario + overrides the env was built for
    std::unique_ptr<sim::Env> env;
    std::string robot;  // "head" or "snake", sent with every frame
  };

  void OnCommand(const msg::EpisodeCommand& command);
  void OnAction(const msg::Action& action);
  void PublishFrame(Slot& slot, bool terminal);
  void PublishReward(const Slot& slot, uint32_t step, const sim::StepOutcome& outcome,
                     uint32_t status, const std::string& detail);
  Counters CountersNow() const;

  std::string id_;
  SimulatorOptions options_;
  std::vector<Slot> slots_;
  std::mutex mutex_;  // slots_ are touched by the command and the action callbacks
  LatencyRecorder latency_;
  std::atomic<uint64_t> steps_{0};
  std::atomic<uint64_t> episodes_{0};
  std::atomic<uint64_t> rejected_actions_{0};
  std::atomic<uint64_t> stale_actions_{0};
  std::atomic<uint64_t> failed_commands_{0};
  transport::Writer<msg::SensorFramePubSubType> frames_;
  transport::Writer<msg::RewardPubSubType> rewards_;
  transport::Reader<msg::EpisodeCommandPubSubType> commands_;
  transport::Reader<msg::ActionPubSubType> actions_;
  StatusPublisher status_;
};

}  // namespace pursuit::services
