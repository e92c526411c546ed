#pragma once
// Perception service: SensorBatch -> ObservationBatch, row by row, by each row's robot
// (robots::Robots()): one feature extractor of that robot per env, reset when a new episode
// attempt starts (the head's tracks a template across frames; the snake's reads one image row).
// The rows of the batches taken at once are answered with one ObservationBatch per simulator and
// actor, on that actor's topic. Each row keeps the step result it came with (its owner reads this
// stream only). Malformed or oversize frames, and frames a robot's extractor cannot use, are
// refused and counted: their row ends the episode with status 3 and the reason. Batches are
// processed in the DDS callback that delivers them: one thread hand-off less per control step.

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <vector>
#include <string>

#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/robots/robot.hpp"
#include "pursuit/services/service.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/transport/routed_writers.hpp"

namespace pursuit::services {

struct PerceptionOptions {
  std::string service_id;
  // The simulators this perception serves, as a glob on their ids ("simulator-hostA-*"); empty:
  // all. With one perception per simulator host, each serves its own host's simulators, and the
  // others' frames are never sent to it (DDS partitions: it does not match their writers).
  std::string simulators;
  robots::PerceptionOptions features;
};

// The status of a row whose frame perception refused.
inline constexpr uint32_t kPerceptionRefused = 3;

class PerceptionService final : public Service {
 public:
  PerceptionService(transport::Participant& participant, PerceptionOptions options);
  void Run() override;

  // Pure processing of one row: the observation row for it (a refused frame's ends the episode).
  msg::ObservationRow Process(const msg::SensorRow& row);

 private:
  struct EnvState {
    uint64_t episode_id = ~0ULL;
    uint32_t attempt = 0;
    const robots::Robot* robot = nullptr;
    std::unique_ptr<robots::FeatureExtractor> extractor;
  };
  Counters CountersNow() const;
  // Extracts the row's features into `out`; false (and `error`) when the frame is refused.
  bool Extract(const msg::SensorRow& row, msg::ObservationRow& out, std::string& error);
  void Refuse(const msg::SensorRow& row, const std::string& error, msg::ObservationRow& out);
  void OnBatches(std::vector<msg::SensorBatch>&& batches);

  std::string id_;
  PerceptionOptions options_;
  std::map<uint32_t, EnvState> envs_;
  std::mutex mutex_;  // callbacks of different transports may overlap
  std::atomic<uint64_t> frames_{0};
  std::atomic<uint64_t> batches_{0};
  std::atomic<uint64_t> refused_{0};
  std::atomic<uint64_t> not_visible_{0};
  transport::RoutedWriters<msg::ObservationBatchPubSubType> observations_;
  transport::Reader<msg::SensorBatchPubSubType> reader_;
  StatusPublisher status_;
};

}  // namespace pursuit::services
