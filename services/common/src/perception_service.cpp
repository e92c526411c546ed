#include "pursuit/services/perception_service.hpp"

#include "pursuit/core/logging.hpp"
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
  if (frame.robot() == "snake") return ProcessSnake(frame, *image, out);
  if (frame.robot() == "head" || frame.robot().empty()) return ProcessHead(frame, *image, out);
  return Refuse(frame, "robot '" + frame.robot() + "' is not known; accepted: head, snake");
}

bool PerceptionService::ProcessSnake(const msg::SensorFrame& frame, const cv::Mat& image,
                                     msg::Observation& out) {
  if (image.type() != CV_8UC3) return Refuse(frame, "snake frames are bgr8");
  if (frame.proprioception().size() != 17) {
    return Refuse(frame, "expected 17 proprioception values (8 joint angles, 8 joint targets, "
                         "head speed), got " +
                             std::to_string(frame.proprioception().size()));
  }
  std::vector<float> features =
      perception::SnakeObservation(image, frame.proprioception(), options_.snake);
  bool visible = false;
  for (int i = 0; i < image.cols; ++i) visible = visible || features[static_cast<size_t>(i)] > 0;
  ++frames_;
  if (!visible) ++not_visible_;
  out.visible(visible);
  out.features(std::move(features));
  return true;
}

bool PerceptionService::ProcessHead(const msg::SensorFrame& frame, const cv::Mat& image,
                                    msg::Observation& out) {
  if (image.type() != CV_8UC1) return Refuse(frame, "head frames are mono8");
  if (frame.proprioception().size() != 2) {
    return Refuse(frame, "expected 2 proprioception values (joint angle, velocity), got " +
                             std::to_string(frame.proprioception().size()));
  }
  auto it = envs_.find(frame.env_id());
  if (it == envs_.end()) {
    it = envs_.emplace(frame.env_id(), EnvState{~0ULL, 0, perception::HeadFeatureExtractor(
                                                                options_.features)})
             .first;
  }
  EnvState& env = it->second;
  if (env.episode_id != frame.episode_id() || env.attempt != frame.attempt() ||
      frame.step() == 0) {
    env.episode_id = frame.episode_id();
    env.attempt = frame.attempt();
    env.extractor.Reset();
  }
  const perception::HeadFeatures f = env.extractor.Process(image);
  ++frames_;
  if (!f.visible) ++not_visible_;
  out.visible(f.visible);
  const auto& p = frame.proprioception();
  out.features({static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(f.x_px),
                static_cast<float>(f.dx_pxps), f.visible ? 1.0F : 0.0F});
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
