#include "mobile_video.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <stdexcept>

#include "pursuit/robots/mobile/mobile_features.hpp"

namespace pursuit::robots::mobile {

namespace {
constexpr int kScale = 4;
}  // namespace

int WriteCameraVideo(const std::string& path, const std::vector<cv::Mat>& frames, double fps) {
  cv::Size size;
  for (const auto& f : frames) {
    if (!f.empty()) {
      size = cv::Size(f.cols * kScale, f.rows * kScale);
      break;
    }
  }
  if (size.area() == 0) return 0;
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, size, true);
  if (!writer.isOpened()) throw std::runtime_error("cannot write video '" + path + "'");
  perception::MobileFeatureExtractor features({});
  const double no_motion[4] = {0, 0, 0, 0};  // the drawing needs the vision, not the velocities
  int written = 0;
  for (const auto& frame : frames) {
    if (frame.empty() || frame.type() != CV_8UC3) continue;
    const perception::MobileFeatures f = features.Process(frame, no_motion);
    cv::Mat big;
    cv::resize(frame, big, size, 0, 0, cv::INTER_NEAREST);
    const double cw = static_cast<double>(size.width) / perception::kCarpetCols;
    const double ch = static_cast<double>(size.height) / perception::kCarpetRows;
    for (int r = 0; r < perception::kCarpetRows; ++r) {
      for (int c = 0; c < perception::kCarpetCols; ++c) {
        const double value = perception::At(f.grid.processed, r, c);
        const int side = static_cast<int>(std::max(2.0, value * 0.9 * std::min(cw, ch)));
        const cv::Point centre(static_cast<int>((c + 0.5) * cw), static_cast<int>((r + 0.5) * ch));
        const bool obstacle = value > features.Config().grid.carpet_threshold;
        cv::rectangle(big, cv::Rect(centre.x - side / 2, centre.y - side / 2, side, side),
                      obstacle ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 220, 0), 1);
      }
    }
    for (const auto& cell : f.grid.targets) {
      cv::rectangle(big, cv::Rect(static_cast<int>(cell.col * cw), static_cast<int>(cell.row * ch),
                                  static_cast<int>(cw), static_cast<int>(ch)),
                    cv::Scalar(0, 255, 255), 1);
    }
    if (f.tracking) {
      const int half = features.Config().tracker.template_px * kScale / 2;
      const cv::Point p(static_cast<int>(f.target_u * kScale), static_cast<int>(f.target_v * kScale));
      cv::rectangle(big, cv::Rect(p.x - half, p.y - half, 2 * half, 2 * half),
                    cv::Scalar(255, 255, 0), 2);
    }
    const double gx = features.Config().goal_col_frac * (frame.cols - 1) * kScale;
    const double gy = features.Config().goal_row_frac * (frame.rows - 1) * kScale;
    cv::drawMarker(big, cv::Point(static_cast<int>(gx), static_cast<int>(gy)),
                   cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 14, 1);
    writer.write(big);
    ++written;
  }
  writer.release();
  return written;
}

}  // namespace pursuit::robots::mobile
