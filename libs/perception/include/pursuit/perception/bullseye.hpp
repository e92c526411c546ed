#pragma once
// The target appearance Pursuit's head scenarios use, as a stored template. The simulator draws
// the same documented pattern (a "bullseye": dark disc of radius R, bright ring from 0.25R to
// 0.55R, dark centre below 0.25R) into its scene; perception only ever sees rendered pixels.

#include <opencv2/core.hpp>

namespace pursuit::perception {

// A square CV_8UC1 template `size_px` wide with a bullseye of diameter `size_px` on mid grey.
cv::Mat MakeBullseyeTemplate(int size_px);

}  // namespace pursuit::perception
