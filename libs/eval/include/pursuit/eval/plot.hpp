#pragma once
// Line plots drawn with OpenCV into PNG files, for reports: axes with tick labels, a legend,
// several series per plot.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace pursuit::eval {

struct Series {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
  cv::Scalar color{200, 60, 20};  // BGR
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 900;
  int height = 360;
};

cv::Mat RenderPlot(const PlotSpec& spec, const std::vector<Series>& series);
// Throws std::runtime_error naming the path when it cannot be written.
void WritePlotPng(const std::string& path, const PlotSpec& spec, const std::vector<Series>& series);

}  // namespace pursuit::eval
