#include "pursuit/services/perception_service.hpp"

#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

namespace {
// The simulators whose frames this perception takes: each simulator also publishes its frames in
// a DDS partition named after its id (simulator_service.cpp), and partitions match by glob.
std::vector<std::string> SimulatorPartitions(const std::string& simulators) {
  if (simulators.empty()) return {};
  return {simulators};
}
}  // namespace

PerceptionService::PerceptionService(transport::Participant& participant,
                                     PerceptionOptions options)
    : id_(options.service_id.empty() ? MakeServiceId("perception") : options.service_id),
      options_(std::move(options)),
      observations_(participant, topics::kObservationBatchPrefix),
      reader_(participant, topics::kSensorBatch, transport::Purpose::kBatch,
              [this](std::vector<msg::SensorBatch>&& b) { OnBatches(std::move(b)); },
              SimulatorPartitions(options_.simulators)),
      status_(participant, ServiceIdentity{id_, "perception", 0}, [this] { return CountersNow(); }) {}

Counters PerceptionService::CountersNow() const {
  return {{"frames", static_cast<double>(frames_.load())},
          {"batches", static_cast<double>(batches_.load())},
          {"refused_frames", static_cast<double>(refused_.load())},
          {"not_visible", static_cast<double>(not_visible_.load())}};
}

void PerceptionService::Refuse(const msg::SensorRow& row, const std::string& error,
                               msg::ObservationRow& out) {
  ++refused_;
  core::Logger("perception")
      ->warn("refusing frame of env {} episode {} step {}: {}", row.env_id(), row.episode_id(),
             row.step(), error);
  out.has_features(false);
  out.features().clear();
  out.terminal(true);
  out.result(FailedStep(row.step(), kPerceptionRefused, "perception refused the frame: " + error));
}

bool PerceptionService::Extract(const msg::SensorRow& row, msg::ObservationRow& out,
                                std::string& error) {
  const auto image = FrameImage(row, error);
  if (!image) return false;
  // Frames of a robot this process does not know (or of none) are refused.
  const robots::Robot* robot = robots::Robots().Find(row.robot());
  if (robot == nullptr) {
    error = "robot '" + row.robot() + "' is not known; accepted: " +
            core::JoinNames(robots::Robots().RobotNames());
    return false;
  }
  auto it = envs_.find(row.env_id());
  if (it == envs_.end() || it->second.robot != robot) {
    EnvState state;
    state.robot = robot;
    state.extractor = robot->MakeFeatureExtractor(options_.features);
    it = envs_.insert_or_assign(row.env_id(), std::move(state)).first;
  }
  EnvState& env = it->second;
  if (env.episode_id != row.episode_id() || env.attempt != row.attempt() || row.step() == 0) {
    env.episode_id = row.episode_id();
    env.attempt = row.attempt();
    env.extractor->Reset();
  }
  robots::Features features;
  if (!env.extractor->Process(*image, row.proprioception(), features, error)) return false;
  ++frames_;
  if (!features.visible) ++not_visible_;
  out.has_features(true);
  out.visible(features.visible);
  out.features(std::move(features.values));
  if (row.record_image()) {
    out.image_width(row.width());
    out.image_height(row.height());
    out.image_encoding(row.encoding());
    out.image(row.data());
  }
  return true;
}

msg::ObservationRow PerceptionService::Process(const msg::SensorRow& row) {
  msg::ObservationRow out;
  out.env_id(row.env_id());
  out.episode_id(row.episode_id());
  out.attempt(row.attempt());
  out.step(row.step());
  out.behaviour(row.behaviour());
  out.owner(row.owner());
  out.terminal(row.terminal());
  out.result(row.result());
  if (!row.has_frame()) return out;  // an episode that ended in an error: passed on as it is
  std::string error;
  try {
    if (!Extract(row, out, error)) Refuse(row, error, out);
  } catch (const std::exception& e) {
    Refuse(row, e.what(), out);
  }
  return out;
}

void PerceptionService::OnBatches(std::vector<msg::SensorBatch>&& batches) {
  std::lock_guard<std::mutex> lock(mutex_);
  // One answer per simulator and actor for everything taken at once: batches of one simulator
  // that arrived together go back as one, which keeps its slots in lock-step.
  std::map<std::pair<std::string, std::string>, msg::ObservationBatch> out;
  for (const auto& batch : batches) {
    ++batches_;
    for (const auto& row : batch.rows()) {
      msg::ObservationBatch& answer = out[{batch.simulator_id(), row.actor()}];
      if (answer.rows().empty()) {
        answer.simulator_id(batch.simulator_id());
        answer.actor(row.actor());
      }
      answer.frame_publish_ns(batch.publish_ns());
      answer.rows().push_back(Process(row));
    }
  }
  for (const auto& [route, answer] : out) observations_.Write(route.second, answer);
}

void PerceptionService::Run() {
  core::Logger("perception")->info("{} ready", id_);
  WaitForStop();
  status_.PublishNow("stopping");
}

}  // namespace pursuit::services
