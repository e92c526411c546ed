#pragma once
// The backing board's printed texture: blurred multi-scale noise with blobs and lines, grey 128
// mean and texture_contrast standard deviation, with the board's fixed bullseyes printed on it.
// Made once per env from a fixed seed, so the board is the same in every episode.

#include <opencv2/core.hpp>

#include <memory>

#include "pursuit/robots/head/head_config.hpp"

namespace pursuit::sim {

struct BoardTexture {
  cv::Mat image;               // CV_8UC1
  double px_per_m = 0.0;       // texture resolution
  double half_width_m = 0.0;   // the board spans x in [-half_width, half_width]
  double half_height_m = 0.0;  // and y in [-half_height, half_height] (camera height is y = 0)
};

BoardTexture MakeBoardTexture(const BoardConfig& board, double target_radius_m);

// The same texture, made once per process for equal arguments and shared read-only between envs
// (making one costs tens of milliseconds). Thread-safe.
std::shared_ptr<const BoardTexture> SharedBoardTexture(const BoardConfig& board,
                                                       double target_radius_m);

}  // namespace pursuit::sim
