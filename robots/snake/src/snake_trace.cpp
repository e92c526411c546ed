#include "pursuit/robots/snake/snake_trace.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "pursuit/coord/transition_assembler.hpp"
#include "pursuit/core/base64.hpp"

namespace pursuit::robots::snake {

eval::SnakeEpisodeResult SnakeResultOf(const coord::CompletedEpisode& episode) {
  eval::SnakeEpisodeResult r;
  r.success = episode.success;
  r.length = static_cast<int>(episode.transitions.size());
  r.total_reward = episode.total_reward;
  if (!episode.rewards.empty()) {
    r.final_distance_m = coord::Lookup(episode.rewards.back().ground_truth, "distance_m", 0.0);
  }
  return r;
}

nlohmann::json SnakeTraceToJson(const coord::CompletedEpisode& episode,
                                const std::map<uint32_t, cv::Mat>& images) {
  nlohmann::json target_x = nlohmann::json::array();
  nlohmann::json target_y = nlohmann::json::array();
  nlohmann::json links = nlohmann::json::array();
  nlohmann::json pngs = nlohmann::json::array();
  for (size_t t = 0; t < episode.rewards.size(); ++t) {
    const auto& gt = episode.rewards[t].ground_truth;
    target_x.push_back(coord::Lookup(gt, "target_x_m", 0.0));
    target_y.push_back(coord::Lookup(gt, "target_y_m", 0.0));
    nlohmann::json row = nlohmann::json::array();
    for (int k = 0;; ++k) {
      const std::string name = "link_" + std::to_string(k);
      const double nan = std::numeric_limits<double>::quiet_NaN();
      const double x = coord::Lookup(gt, name + "_x_m", nan);
      if (std::isnan(x)) break;
      row.push_back(x);
      row.push_back(coord::Lookup(gt, name + "_y_m", 0.0));
    }
    links.push_back(std::move(row));
    auto image = images.find(static_cast<uint32_t>(t + 1));
    if (image == images.end()) {
      pngs.push_back(nullptr);
    } else {
      std::vector<uint8_t> png;
      cv::imencode(".png", image->second, png);
      pngs.push_back(core::Base64Encode(png));
    }
  }
  return {{"target_x_m", target_x}, {"target_y_m", target_y}, {"links_xy_m", links},
          {"sensor_png_base64", pngs}};
}

SnakeTrace SnakeTraceFromJson(const nlohmann::json& json) {
  SnakeTrace trace;
  if (!json.is_object() || !json.contains("links_xy_m")) return trace;
  const auto& links = json["links_xy_m"];
  for (size_t t = 0; t < links.size(); ++t) {
    eval::SnakeViewState s;
    for (size_t i = 0; i + 1 < links[t].size(); i += 2) {
      s.links.emplace_back(links[t][i].get<double>(), links[t][i + 1].get<double>());
    }
    s.target = {json["target_x_m"][t].get<double>(), json["target_y_m"][t].get<double>()};
    trace.states.push_back(std::move(s));
    cv::Mat image;
    if (json.contains("sensor_png_base64") && t < json["sensor_png_base64"].size() &&
        json["sensor_png_base64"][t].is_string()) {
      const auto bytes = core::Base64Decode(json["sensor_png_base64"][t].get<std::string>());
      image = cv::imdecode(bytes, cv::IMREAD_COLOR);
    }
    trace.images.push_back(image);
  }
  return trace;
}

std::vector<std::string> WriteSnakeTraceFiles(const std::string& prefix, const std::string& title,
                                              const SnakeTrace& trace, double fps) {
  std::vector<std::string> written;
  if (trace.states.empty()) return written;
  const std::string plot = prefix + "trajectory.png";
  eval::WriteSnakeTrajectoryPlot(plot, trace.states, title);
  written.push_back(plot);
  const std::string video = prefix + "episode.avi";
  eval::SnakeVideoWriter writer(video, fps);
  for (size_t t = 0; t < trace.states.size(); ++t) writer.AddFrame(trace.states[t], trace.images[t]);
  writer.Close();
  written.push_back(video);
  return written;
}

}  // namespace pursuit::robots::snake
