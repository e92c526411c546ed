#pragma once
// Drawing helpers shared by the line plots (plot.cpp) and the snake's top views (snake_view.cpp):
// tick steps and labels, and centred or vertical text in OpenCV's Hershey font.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <string>

namespace pursuit::eval::plot_text {

inline constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// A 1, 2 or 5 times a power of ten close to span / ticks.
double NiceStep(double span, int ticks);
// `v` with as many decimals as `step` needs, never "-0".
std::string TickLabel(double v, double step);
// Black text whose baseline is centred on `centre_baseline`.
void PutCentred(cv::Mat& img, const std::string& text, cv::Point centre_baseline, double scale);
// Black text on white rotated 90 degrees counter-clockwise, centred on `centre`, clipped.
void PutVertical(cv::Mat& img, const std::string& text, cv::Point centre, double scale);

}  // namespace pursuit::eval::plot_text
