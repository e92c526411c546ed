#pragma once
// One finished snake episode as the evaluator reports it: its success and length for the
// metrics, and for the first episode a trace (link and target positions per step from the
// rewards' ground truth, and the sensor images as PNG, base64) from which clients draw the
// trajectory plot and the video. Step t of the trace is the state after action t.

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <map>
#include <string>
#include <vector>

#include "pursuit/coord/transition_assembler.hpp"
#include "pursuit/robots/snake/snake_metrics.hpp"
#include "pursuit/robots/snake/snake_view.hpp"

namespace pursuit::robots::snake {

eval::SnakeEpisodeResult SnakeResultOf(const coord::CompletedEpisode& episode);

// `images` maps the frame's step (0 = after reset) to the sensor image; missing ones are null.
nlohmann::json SnakeTraceToJson(const coord::CompletedEpisode& episode,
                                const std::map<uint32_t, cv::Mat>& images);

struct SnakeTrace {
  std::vector<eval::SnakeViewState> states;  // one per step, after its action
  std::vector<cv::Mat> images;               // the image seen after each step (may be empty)
};
SnakeTrace SnakeTraceFromJson(const nlohmann::json& json);

// Writes <prefix>trajectory.png and <prefix>episode.avi; returns the file names written.
std::vector<std::string> WriteSnakeTraceFiles(const std::string& prefix, const std::string& title,
                                              const SnakeTrace& trace, double fps);

}  // namespace pursuit::robots::snake
