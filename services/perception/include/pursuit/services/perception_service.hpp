#pragma once
// Perception service: SensorFrame -> Observation, by the frame's robot (robots::Robots()): one
// feature extractor of that robot per env, reset when a new episode attempt starts (the head's
// tracks a template across frames; the snake's reads one image row). Malformed or oversize
// frames, and frames a robot's extractor cannot use, are refused and counted; no observation is
// published for them. Frames are processed in the DDS callback that delivers them: one thread
// hand-off less per control step.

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

namespace pursuit::services {

struct PerceptionOptions {
  std::string service_id;
  robots::PerceptionOptions features;
};

class PerceptionService final : public Service {
 public:
  PerceptionService(transport::Participant& participant, PerceptionOptions options);
  void Run() override;

  // Pure processing of one frame (also used by the in-process benchmark); false when refused.
  bool Process(const msg::SensorFrame& frame, msg::Observation& out);

 private:
  struct EnvState {
    uint64_t episode_id = ~0ULL;
    uint32_t attempt = 0;
    const robots::Robot* robot = nullptr;
    std::unique_ptr<robots::FeatureExtractor> extractor;
  };
  Counters CountersNow() const;
  bool Refuse(const msg::SensorFrame& frame, const std::string& error);

  std::string id_;
  PerceptionOptions options_;
  std::map<uint32_t, EnvState> envs_;
  void OnFrames(std::vector<msg::SensorFrame>&& frames);
  std::mutex mutex_;  // callbacks of different transports may overlap
  std::atomic<uint64_t> frames_{0};
  std::atomic<uint64_t> refused_{0};
  std::atomic<uint64_t> not_visible_{0};
  transport::Writer<msg::ObservationPubSubType> observations_;
  transport::Reader<msg::SensorFramePubSubType> reader_;
  StatusPublisher status_;
};

}  // namespace pursuit::services
