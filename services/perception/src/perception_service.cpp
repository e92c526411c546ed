#include "pursuit/services/perception_service.hpp"

#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

PerceptionService::PerceptionService(transport::Participant& participant,
                                     PerceptionOptions options)
    : id_(options.service_id.empty() ? MakeServiceId("perception") : options.service_id),
      options_(std::move(options)),
      observations_(participant, topics::kObservation, transport::Purpose::kControl),
      reader_(participant, topics::kSensorFrame, transport::Purpose::kControl,
              [this](std::vector<msg::SensorFrame>&& f) { OnFrames(std::move(f)); }),
      status_(participant, ServiceIdentity{id_, "perception", 0}, [this] { return CountersNow(); }) {}

Counters PerceptionService::CountersNow() const {
  return {{"frames", static_cast<double>(frames_.load())},
          {"refused_frames", static_cast<double>(refused_.load())},
          {"not_visible", static_cast<double>(not_visible_.load())}};
}

bool PerceptionService::Refuse(const msg::SensorFrame& frame, const std::string& error) {
  ++refused_;
  core::Logger("perception")
      ->warn("refusing frame of env {} episode {} step {}: {}", frame.env_id(), frame.episode_id(),
             frame.step(), error);
  return false;
}

bool PerceptionService::Process(const msg::SensorFrame& frame, msg::Observation& out) {
  std::string error;
  const auto image = FrameImage(frame, error);
  if (!image) return Refuse(frame, error);
  out.env_id(frame.env_id());
  out.episode_id(frame.episode_id());
  out.attempt(frame.attempt());
  out.step(frame.step());
  out.behaviour(frame.behaviour());
  out.actor(frame.actor());
  out.frame_publish_ns(frame.publish_ns());
  out.terminal(frame.terminal());
  // Frames of a robot this process does not know (or of none) are refused.
  const robots::Robot* robot = robots::Robots().Find(frame.robot());
  if (robot == nullptr) {
    return Refuse(frame, "robot '" + frame.robot() + "' is not known; accepted: " +
                             core::JoinNames(robots::Robots().RobotNames()));
  }
  auto it = envs_.find(frame.env_id());
  if (it == envs_.end() || it->second.robot != robot) {
    EnvState state;
    state.robot = robot;
    state.extractor = robot->MakeFeatureExtractor(options_.features);
    it = envs_.insert_or_assign(frame.env_id(), std::move(state)).first;
  }
  EnvState& env = it->second;
  if (env.episode_id != frame.episode_id() || env.attempt != frame.attempt() ||
      frame.step() == 0) {
    env.episode_id = frame.episode_id();
    env.attempt = frame.attempt();
    env.extractor->Reset();
  }
  robots::Features features;
  std::string why;
  if (!env.extractor->Process(*image, frame.proprioception(), features, why)) {
    return Refuse(frame, why);
  }
  ++frames_;
  if (!features.visible) ++not_visible_;
  out.visible(features.visible);
  out.features(std::move(features.values));
  return true;
}

void PerceptionService::OnFrames(std::vector<msg::SensorFrame>&& frames) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& frame : frames) {
    try {
      msg::Observation obs;
      if (Process(frame, obs)) observations_.Write(obs);
    } catch (const std::exception& e) {  // never across the DDS callback
      ++refused_;
      core::Logger("perception")->error("frame of env {}: {}", frame.env_id(), e.what());
    }
  }
}

void PerceptionService::Run() {
  core::Logger("perception")->info("{} ready", id_);
  WaitForStop();
  status_.PublishNow("stopping");
}

}  // namespace pursuit::services
