#include "pursuit/services/convert.hpp"

#include <stdexcept>

namespace pursuit::services {

void FillSensorRow(const sim::SensorReading& reading, msg::SensorRow& row) {
  const cv::Mat& img = reading.image;
  if (img.type() != CV_8UC1 && img.type() != CV_8UC3) {
    throw std::invalid_argument("FillSensorRow: images are 8-bit grey or BGR");
  }
  const int channels = img.channels();
  row.has_frame(true);
  row.width(static_cast<uint16_t>(img.cols));
  row.height(static_cast<uint16_t>(img.rows));
  row.encoding(channels == 1 ? "mono8" : "bgr8");
  auto& data = row.data();
  const size_t row_bytes = static_cast<size_t>(img.cols) * static_cast<size_t>(channels);
  data.resize(row_bytes * static_cast<size_t>(img.rows));
  for (int r = 0; r < img.rows; ++r) {
    const uint8_t* line = img.ptr<uint8_t>(r);
    std::copy(line, line + row_bytes, data.begin() + static_cast<ptrdiff_t>(r * row_bytes));
  }
  row.proprioception(reading.proprioception);
  row.sim_time_s(reading.time_s);
}

std::optional<cv::Mat> ImageView(int width, int height, const std::string& encoding,
                                 const std::vector<uint8_t>& data, std::string& error) {
  int channels = 0;
  if (encoding == "mono8") {
    channels = 1;
  } else if (encoding == "bgr8") {
    channels = 3;
  } else {
    error = "encoding '" + encoding + "' is not supported; accepted: mono8, bgr8";
    return std::nullopt;
  }
  if (width <= 0 || height <= 0 || width > kMaxFrameSide || height > kMaxFrameSide) {
    error = "frame size " + std::to_string(width) + "x" + std::to_string(height) +
            " is out of range; accepted: 1.." + std::to_string(kMaxFrameSide) + " per side";
    return std::nullopt;
  }
  const size_t expected =
      static_cast<size_t>(width) * static_cast<size_t>(height) * static_cast<size_t>(channels);
  if (data.size() != expected) {
    error = "frame carries " + std::to_string(data.size()) + " bytes, expected " +
            std::to_string(expected) + " for " + std::to_string(width) + "x" +
            std::to_string(height) + " " + encoding;
    return std::nullopt;
  }
  // A view, no copy: the message outlives the use of the image.
  return cv::Mat(height, width, channels == 1 ? CV_8UC1 : CV_8UC3,
                 const_cast<uint8_t*>(data.data()));
}

std::optional<cv::Mat> FrameImage(const msg::SensorRow& row, std::string& error) {
  return ImageView(row.width(), row.height(), row.encoding(), row.data(), error);
}

std::optional<cv::Mat> RecordedImage(const msg::ObservationRow& row, std::string& error) {
  return ImageView(row.image_width(), row.image_height(), row.image_encoding(), row.image(),
                   error);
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

msg::StepResult ToMsg(uint32_t step, const std::vector<double>& action,
                      uint32_t policy_version, const sim::StepOutcome& outcome) {
  msg::StepResult r;
  r.present(true);
  r.step(step);
  // What the robot executed (a veto's replacement) is what the transition learns from.
  const std::vector<double>& executed =
      outcome.executed_action.empty() ? action : outcome.executed_action;
  r.action(std::vector<float>(executed.begin(), executed.end()));
  r.policy_version(policy_version);
  r.reward(outcome.reward);
  r.terms(ToMsg(outcome.terms));
  r.terminated(outcome.terminated);
  r.truncated(outcome.truncated);
  r.success(outcome.success);
  return r;
}

msg::StepResult FailedStep(uint32_t step, uint32_t status, const std::string& detail) {
  msg::StepResult r;
  r.present(true);
  r.step(step);
  r.status(status);
  r.status_detail(detail);
  return r;
}

coord::StepObservation FromMsg(const msg::ObservationRow& row) {
  return coord::StepObservation{row.features(), row.visible(), row.terminal()};
}

coord::StepAction ExecutedAction(const msg::StepResult& result, const std::string& behaviour) {
  return coord::StepAction{result.action(), behaviour};
}

coord::StepReward FromMsg(const msg::StepResult& result) {
  coord::StepReward r;
  r.reward = result.reward();
  r.terminated = result.terminated();
  r.truncated = result.truncated();
  r.success = result.success();
  r.status = result.status();
  r.status_detail = result.status_detail();
  r.terms = FromMsg(result.terms());
  r.ground_truth = FromMsg(result.ground_truth());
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

coord::EpisodeKey KeyOf(const msg::ObservationRow& m) { return {m.episode_id(), m.attempt()}; }

learn::Matrix ObservationRows(const std::vector<const msg::ObservationRow*>& batch, int size) {
  learn::Matrix input = learn::Matrix::Zero(static_cast<Eigen::Index>(batch.size()), size);
  for (size_t i = 0; i < batch.size(); ++i) {
    const auto& f = batch[i]->features();
    const int n = std::min(size, static_cast<int>(f.size()));
    for (int j = 0; j < n; ++j) input(static_cast<Eigen::Index>(i), j) = f[static_cast<size_t>(j)];
  }
  return input;
}

msg::ActionRow MakeActionRow(const msg::ObservationRow& obs, const learn::Matrix& actions,
                             Eigen::Index row, uint32_t policy_version) {
  msg::ActionRow a;
  a.env_id(obs.env_id());
  a.episode_id(obs.episode_id());
  a.attempt(obs.attempt());
  a.step(obs.step());
  a.policy_version(policy_version);
  std::vector<float> values(static_cast<size_t>(actions.cols()));
  for (Eigen::Index j = 0; j < actions.cols(); ++j) {
    values[static_cast<size_t>(j)] = static_cast<float>(actions(row, j));
  }
  a.values(std::move(values));
  return a;
}

}  // namespace pursuit::services
