#pragma once
// Seed 001's free-space sensor: a 5 x 7 grid of 8 x 8 sum-of-absolute-difference correlations
// against a carpet template. The image is first reduced to 56 x 40 (7 x 8 by 5 x 8) by area
// averaging, so that the 35 windows tile the whole view (the seed's card correlated 8 x 8 patches
// of its video; ours has 2 x 2 pixels per patch value). C in [0, 1] is a dissimilarity: 0 is a
// perfect carpet match, 1 is a mean difference of `full_scale` grey levels or more.
//
// Processing, in the seed's order (§2, §4):
//   1. targets are detected on the raw grid: a cell that is not carpet while every neighbour it
//      has (8-neighbourhood, inside the grid) is carpet;
//   2. horizontal smoothing with the left and right neighbours;
//   3. the bottom-up constraint: a non-carpet cell makes every cell above it non-carpet (C is
//      raised to at least its value);
//   4. smoothing between frames (exponential).
// Row 0 is the top of the image (far), row 4 the bottom (near the robot).

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <vector>

namespace pursuit::perception {

inline constexpr int kCarpetRows = 5;
inline constexpr int kCarpetCols = 7;
inline constexpr int kCarpetCells = kCarpetRows * kCarpetCols;
inline constexpr int kCarpetWindowPx = 8;

using CarpetGrid = std::array<double, kCarpetCells>;  // row-major, row 0 = top

struct CarpetGridConfig {
  double full_scale = 48.0;        // mean absolute difference that maps to C = 1
  double carpet_threshold = 0.35;  // C above this: not carpet
  double horizontal_weight = 0.2;  // each neighbour's weight in the horizontal smoothing
  double temporal_weight = 0.5;    // previous frame's weight in the smoothing between frames
};

struct CarpetCell {
  int row = 0, col = 0;
};

inline double& At(CarpetGrid& g, int row, int col) { return g[row * kCarpetCols + col]; }
inline double At(const CarpetGrid& g, int row, int col) { return g[row * kCarpetCols + col]; }

// The image reduced to the grid's resolution (56 x 40, CV_8UC3 or CV_8UC1 as given).
cv::Mat ReduceToGrid(const cv::Mat& image);
// The template: the reduced image's bottom-centre window (the carpet just ahead of the robot).
cv::Mat CaptureCarpetTemplate(const cv::Mat& image);
// Step 0: C of every cell against `carpet_template` (an 8 x 8 patch of the reduced image).
CarpetGrid RawCarpetGrid(const cv::Mat& image, const cv::Mat& carpet_template,
                         const CarpetGridConfig& config);
// Step 1: cells that are not carpet but surrounded by carpet, most dissimilar first.
std::vector<CarpetCell> DetectTargets(const CarpetGrid& raw, const CarpetGridConfig& config);
// Step 2.
CarpetGrid SmoothHorizontally(const CarpetGrid& grid, const CarpetGridConfig& config);
// Step 3.
CarpetGrid ApplyBottomUp(const CarpetGrid& grid, const CarpetGridConfig& config);

// Steps 0-4 over a sequence of frames of one episode.
class CarpetGridProcessor {
 public:
  explicit CarpetGridProcessor(CarpetGridConfig config) : config_(config) {}
  // Forgets the previous frame and the template: the next frame captures a new one.
  void Reset();
  struct Result {
    CarpetGrid raw{};
    CarpetGrid processed{};            // after step 4: the state the learner sees
    std::vector<CarpetCell> targets;   // step 1 on the raw grid
  };
  Result Process(const cv::Mat& image);
  const cv::Mat& Template() const { return template_; }
  const CarpetGridConfig& Config() const { return config_; }

 private:
  CarpetGridConfig config_;
  cv::Mat template_;
  std::optional<CarpetGrid> previous_;
};

}  // namespace pursuit::perception
