#pragma once
// Perception service: SensorFrame -> Observation, by the frame's robot:
//   head  (mono8, 2 proprioception values): one head feature extractor (template tracker) per
//         env, reset when a new episode attempt starts; the observation is the head state of
//         seed 000 Fig. 4: [theta, theta_dot, x_px, dx_pxps, visible];
//   snake (bgr8, 17 proprioception values): stateless, seed 002 §4.1.3: the one-hot red pixels
//         of the row above the ground, then the proprioception (49 values).
// Malformed or oversize frames are
// refused and counted; no observation is published for them. Frames are processed in the DDS
// callback that delivers them: one thread hand-off less per control step.

#include <atomic>
#include <map>
#include <mutex>
#include <vector>
#include <string>

#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/perception/head_features.hpp"
#include "pursuit/perception/snake_features.hpp"
#include "pursuit/services/service.hpp"
#include "pursuit/services/status_board.hpp"

namespace pursuit::services {

struct PerceptionOptions {
  std::string service_id;
  perception::HeadFeatureConfig features;
  perception::SnakeFeatureConfig snake;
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
    perception::HeadFeatureExtractor extractor;
  };
  Counters CountersNow() const;
  bool ProcessHead(const msg::SensorFrame& frame, const cv::Mat& image, msg::Observation& out);
  bool ProcessSnake(const msg::SensorFrame& frame, const cv::Mat& image, msg::Observation& out);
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
