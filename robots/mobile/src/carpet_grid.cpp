#include "pursuit/robots/mobile/carpet_grid.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>

#include "pursuit/perception/sad_tracker.hpp"

namespace pursuit::perception {

cv::Mat ReduceToGrid(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("carpet grid: empty image");
  cv::Mat reduced;
  cv::resize(image, reduced, cv::Size(kCarpetCols * kCarpetWindowPx, kCarpetRows * kCarpetWindowPx),
             0, 0, cv::INTER_AREA);
  return reduced;
}

cv::Mat CaptureCarpetTemplate(const cv::Mat& image) {
  const cv::Mat reduced = ReduceToGrid(image);
  const int col = kCarpetCols / 2;
  const int row = kCarpetRows - 1;
  return reduced(cv::Rect(col * kCarpetWindowPx, row * kCarpetWindowPx, kCarpetWindowPx,
                          kCarpetWindowPx))
      .clone();
}

CarpetGrid RawCarpetGrid(const cv::Mat& image, const cv::Mat& carpet_template,
                         const CarpetGridConfig& config) {
  const cv::Mat reduced = ReduceToGrid(image);
  if (carpet_template.type() != reduced.type() || carpet_template.rows != kCarpetWindowPx ||
      carpet_template.cols != kCarpetWindowPx) {
    throw std::invalid_argument("carpet grid: the template is not an 8 x 8 patch of this image type");
  }
  const double values = kCarpetWindowPx * kCarpetWindowPx * reduced.channels();
  CarpetGrid grid{};
  for (int r = 0; r < kCarpetRows; ++r) {
    for (int c = 0; c < kCarpetCols; ++c) {
      const double sad = SumOfAbsoluteDifferences(reduced, carpet_template, c * kCarpetWindowPx,
                                                  r * kCarpetWindowPx);
      At(grid, r, c) = std::min(1.0, sad / values / config.full_scale);
    }
  }
  return grid;
}

std::vector<CarpetCell> DetectTargets(const CarpetGrid& raw, const CarpetGridConfig& config) {
  std::vector<CarpetCell> found;
  for (int r = 0; r < kCarpetRows; ++r) {
    for (int c = 0; c < kCarpetCols; ++c) {
      if (At(raw, r, c) <= config.carpet_threshold) continue;
      bool surrounded = true;
      for (int dr = -1; dr <= 1 && surrounded; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int rr = r + dr, cc = c + dc;
          if ((dr == 0 && dc == 0) || rr < 0 || rr >= kCarpetRows || cc < 0 || cc >= kCarpetCols) {
            continue;
          }
          if (At(raw, rr, cc) > config.carpet_threshold) {
            surrounded = false;
            break;
          }
        }
      }
      if (surrounded) found.push_back({r, c});
    }
  }
  std::stable_sort(found.begin(), found.end(), [&](const CarpetCell& a, const CarpetCell& b) {
    return At(raw, a.row, a.col) > At(raw, b.row, b.col);
  });
  return found;
}

CarpetGrid SmoothHorizontally(const CarpetGrid& grid, const CarpetGridConfig& config) {
  const double w = config.horizontal_weight;
  CarpetGrid out{};
  for (int r = 0; r < kCarpetRows; ++r) {
    for (int c = 0; c < kCarpetCols; ++c) {
      const double left = At(grid, r, std::max(0, c - 1));  // edges repeat themselves
      const double right = At(grid, r, std::min(kCarpetCols - 1, c + 1));
      At(out, r, c) = (1.0 - 2.0 * w) * At(grid, r, c) + w * left + w * right;
    }
  }
  return out;
}

CarpetGrid ApplyBottomUp(const CarpetGrid& grid, const CarpetGridConfig& config) {
  CarpetGrid out = grid;
  for (int c = 0; c < kCarpetCols; ++c) {
    for (int r = kCarpetRows - 2; r >= 0; --r) {
      const double below = At(out, r + 1, c);
      if (below > config.carpet_threshold) At(out, r, c) = std::max(At(out, r, c), below);
    }
  }
  return out;
}

void CarpetGridProcessor::Reset() {
  template_ = cv::Mat();
  previous_.reset();
}

CarpetGridProcessor::Result CarpetGridProcessor::Process(const cv::Mat& image) {
  if (template_.empty()) template_ = CaptureCarpetTemplate(image);
  Result result;
  result.raw = RawCarpetGrid(image, template_, config_);
  result.targets = DetectTargets(result.raw, config_);
  CarpetGrid grid = ApplyBottomUp(SmoothHorizontally(result.raw, config_), config_);
  if (previous_) {
    const double a = config_.temporal_weight;
    for (int i = 0; i < kCarpetCells; ++i) grid[i] = a * (*previous_)[i] + (1.0 - a) * grid[i];
  }
  previous_ = grid;
  result.processed = grid;
  return result;
}

}  // namespace pursuit::perception
