#include "pursuit/services/convert.hpp"

#include <stdexcept>

namespace pursuit::services {

void FillSensorFrame(const sim::SensorReading& reading, msg::SensorFrame& frame) {
  const cv::Mat& img = reading.image;
  if (img.type() != CV_8UC1 && img.type() != CV_8UC3) {
    throw std::invalid_argument("FillSensorFrame: images are 8-bit grey or BGR");
  }
  const int channels = img.channels();
  frame.width(static_cast<uint16_t>(img.cols));
  frame.height(static_cast<uint16_t>(img.rows));
  frame.encoding(channels == 1 ? "mono8" : "bgr8");
  auto& data = frame.data();
  const size_t row_bytes = static_cast<size_t>(img.cols) * static_cast<size_t>(channels);
  data.resize(row_bytes * static_cast<size_t>(img.rows));
  for (int r = 0; r < img.rows; ++r) {
    const uint8_t* row = img.ptr<uint8_t>(r);
    std::copy(row, row + row_bytes, data.begin() + static_cast<ptrdiff_t>(r * row_bytes));
  }
  frame.proprioception(reading.proprioception);
  frame.sim_time_s(reading.time_s);
}

std::optional<cv::Mat> FrameImage(const msg::SensorFrame& frame, std::string& error) {
  int channels = 0;
  if (frame.encoding() == "mono8") {
    channels = 1;
  } else if (frame.encoding() == "bgr8") {
    channels = 3;
  } else {
    error = "encoding '" + frame.encoding() + "' is not supported; accepted: mono8, bgr8";
    return std::nullopt;
  }
  const int w = frame.width();
  const int h = frame.height();
  if (w <= 0 || h <= 0 || w > kMaxFrameSide || h > kMaxFrameSide) {
    error = "frame size " + std::to_string(w) + "x" + std::to_string(h) +
            " is out of range; accepted: 1.." + std::to_string(kMaxFrameSide) + " per side";
    return std::nullopt;
  }
  const size_t expected =
      static_cast<size_t>(w) * static_cast<size_t>(h) * static_cast<size_t>(channels);
  if (frame.data().size() != expected) {
    error = "frame carries " + std::to_string(frame.data().size()) + " bytes, expected " +
            std::to_string(expected) + " for " + std::to_string(w) + "x" + std::to_string(h) +
            " " + frame.encoding();
    return std::nullopt;
  }
  // A view, no copy: the frame outlives the use of the image.
  return cv::Mat(h, w, channels == 1 ? CV_8UC1 : CV_8UC3,
                 const_cast<uint8_t*>(frame.data().data()));
}

std::vector<msg::NamedValue> ToMsg(const sim::NamedValues& values) {
  std::vector<msg::NamedValue> out;
  out.reserve(values.size());
  for (const auto& [name, value] : values) {
    msg::NamedValue nv;
    nv.name(name);
    nv.value(value);
    out.push_back(std::move(nv));
  }
  return out;
}

coord::NamedValues FromMsg(const std::vector<msg::NamedValue>& values) {
  coord::NamedValues out;
  out.reserve(values.size());
  for (const auto& nv : values) out.emplace_back(nv.name(), nv.value());
  return out;
}

coord::StepObservation FromMsg(const msg::Observation& obs) {
  return coord::StepObservation{obs.features(), obs.visible(), obs.terminal()};
}

coord::StepAction FromMsg(const msg::Action& action) {
  return coord::StepAction{action.values(), action.behaviour()};
}

coord::StepReward FromMsg(const msg::Reward& reward) {
  coord::StepReward r;
  r.reward = reward.reward();
  r.terminated = reward.terminated();
  r.truncated = reward.truncated();
  r.success = reward.success();
  r.status = reward.status();
  r.status_detail = reward.status_detail();
  r.terms = FromMsg(reward.terms());
  r.ground_truth = FromMsg(reward.ground_truth());
  return r;
}

msg::Transition ToMsg(const coord::Transition& t) {
  msg::Transition m;
  m.episode_id(t.episode_id);
  m.attempt(t.attempt);
  m.step(t.step);
  m.behaviour(t.behaviour);
  m.observation(t.observation);
  m.action(t.action);
  m.reward(t.reward);
  m.next_observation(t.next_observation);
  m.terminated(t.terminated);
  m.truncated(t.truncated);
  return m;
}

coord::EpisodeKey KeyOf(const msg::Observation& m) { return {m.episode_id(), m.attempt()}; }
coord::EpisodeKey KeyOf(const msg::Action& m) { return {m.episode_id(), m.attempt()}; }
coord::EpisodeKey KeyOf(const msg::Reward& m) { return {m.episode_id(), m.attempt()}; }

learn::Matrix ObservationRows(const std::vector<const msg::Observation*>& batch, int size) {
  learn::Matrix input = learn::Matrix::Zero(static_cast<Eigen::Index>(batch.size()), size);
  for (size_t i = 0; i < batch.size(); ++i) {
    const auto& f = batch[i]->features();
    const int n = std::min(size, static_cast<int>(f.size()));
    for (int j = 0; j < n; ++j) input(static_cast<Eigen::Index>(i), j) = f[static_cast<size_t>(j)];
  }
  return input;
}

msg::Action MakeAction(const msg::Observation& obs, const learn::Matrix& actions, Eigen::Index row,
                       const std::string& behaviour, uint32_t policy_version) {
  msg::Action a;
  a.env_id(obs.env_id());
  a.episode_id(obs.episode_id());
  a.attempt(obs.attempt());
  a.step(obs.step());
  a.behaviour(behaviour);
  a.policy_version(policy_version);
  a.frame_publish_ns(obs.frame_publish_ns());
  std::vector<float> values(static_cast<size_t>(actions.cols()));
  for (Eigen::Index j = 0; j < actions.cols(); ++j) {
    values[static_cast<size_t>(j)] = static_cast<float>(actions(row, j));
  }
  a.values(std::move(values));
  return a;
}

}  // namespace pursuit::services
