#pragma once
// The target pattern shared by the board and the moving targets: a dark disc (grey 30) of radius
// R, a bright ring (grey 225) for 0.25R <= r < 0.55R and a dark centre below 0.25R, drawn
// anti-aliased by 4x4 supersampling over the pixels it covers.

#include <opencv2/core.hpp>

namespace pursuit::sim {

inline constexpr double kBullseyeDark = 30.0;
inline constexpr double kBullseyeBright = 225.0;
inline constexpr double kBullseyeRingInner = 0.25;  // fractions of R
inline constexpr double kBullseyeRingOuter = 0.55;

// Draws onto a CV_8UC1 image. (x, y) in continuous pixel coordinates: pixel (i, j) covers
// [j, j+1) x [i, i+1), so pixel-index coordinates are (x - 0.5, y - 0.5).
void DrawBullseye(cv::Mat& image, double x, double y, double radius_px);

}  // namespace pursuit::sim
