#include "pursuit/eval/plot_text.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pursuit::eval::plot_text {

double NiceStep(double span, int ticks) {
  const double raw = span / ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double nice = norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0;
  return nice * mag;
}

std::string TickLabel(double v, double step) {
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 9);
  if (std::abs(v) < step * 1e-6) v = 0.0;  // no "-0.0"
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

void PutCentred(cv::Mat& img, const std::string& text, cv::Point centre_baseline, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::putText(img, text, {centre_baseline.x - size.width / 2, centre_baseline.y}, kFont, scale,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

void PutVertical(cv::Mat& img, const std::string& text, cv::Point centre, double scale) {
  if (text.empty()) return;
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::Mat strip(size.height + baseline + 4, size.width + 4, img.type(), cv::Scalar(255, 255, 255));
  cv::putText(strip, text, {2, size.height + 2}, kFont, scale, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect dst(centre.x - rotated.cols / 2, centre.y - rotated.rows / 2, rotated.cols,
               rotated.rows);
  dst &= cv::Rect(0, 0, img.cols, img.rows);
  if (dst.area() == 0) return;
  const cv::Rect src(dst.x - (centre.x - rotated.cols / 2), dst.y - (centre.y - rotated.rows / 2),
                     dst.width, dst.height);
  rotated(src).copyTo(img(dst));
}

}  // namespace pursuit::eval::plot_text
