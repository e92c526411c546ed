#include "pursuit/robots/mobile/mobile_features.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pursuit/robots/mobile/mobile_observation.hpp"

namespace pursuit::learn {
std::vector<std::string> MobileObservationNames() {
  std::vector<std::string> names;
  for (int r = 0; r < perception::kCarpetRows; ++r) {
    for (int c = 0; c < perception::kCarpetCols; ++c) {
      names.push_back("C" + std::to_string(r) + "_" + std::to_string(c));
    }
  }
  for (const char* n : {"t", "r", "ts", "rs", "x", "y", "dx", "dy", "tracking"}) {
    names.emplace_back(n);
  }
  return names;
}
}  // namespace pursuit::learn

namespace pursuit::perception {

namespace {
cv::Vec3d MeanColour(const cv::Mat& patch) {
  const cv::Scalar m = cv::mean(patch);
  return {m[0], m[1], m[2]};
}
}  // namespace

MobileFeatureExtractor::MobileFeatureExtractor(MobileFeatureConfig config)
    : config_(config), grid_(config.grid), tracker_(config.tracker) {}

void MobileFeatureExtractor::Reset() {
  grid_.Reset();
  tracker_.Reset();
  have_previous_ = false;
}

bool MobileFeatureExtractor::StillAnObject(const cv::Mat& bgr, double u, double v) const {
  const cv::Vec3d carpet = MeanColour(grid_.Template());
  const int side = config_.tracker.template_px;
  // Surrounded by carpet, as a detected target is: the ring of pixels `ring` px outside the
  // patch is mostly carpet. A wall's or a pillar's edge, where a template drifts once its object
  // has left the view, is not.
  const int ring = side / 2 + config_.surround_px;
  int carpet_px = 0, ring_px = 0;
  for (int dy = -ring; dy <= ring; ++dy) {
    for (int dx = -ring; dx <= ring; ++dx) {
      if (std::abs(dx) != ring && std::abs(dy) != ring) continue;
      const int x = static_cast<int>(std::lround(u)) + dx, y = static_cast<int>(std::lround(v)) + dy;
      if (x < 0 || y < 0 || x >= bgr.cols || y >= bgr.rows) continue;
      const auto& p = bgr.at<cv::Vec3b>(y, x);
      double d = 0;
      for (int k = 0; k < 3; ++k) d += std::abs(p[k] - carpet[k]);
      ++ring_px;
      carpet_px += d <= config_.object_contrast ? 1 : 0;
    }
  }
  if (ring_px == 0 || carpet_px < config_.surround_carpet_frac * ring_px) return false;
  const int x0 = std::clamp(static_cast<int>(std::lround(u - (side - 1) / 2.0)), 0, bgr.cols - side);
  const int y0 = std::clamp(static_cast<int>(std::lround(v - (side - 1) / 2.0)), 0, bgr.rows - side);
  for (int y = y0; y < y0 + side; ++y) {
    const auto* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = x0; x < x0 + side; ++x) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += std::abs(row[x][k] - carpet[k]);
      if (d > config_.object_contrast) return true;
    }
  }
  return false;
}

MobileFeatures MobileFeatureExtractor::Process(const cv::Mat& bgr,
                                               std::span<const double> proprioception) {
  if (bgr.type() != CV_8UC3) {
    throw std::invalid_argument("mobile frames are bgr8 (CV_8UC3)");
  }
  if (proprioception.size() != 4) {
    throw std::invalid_argument("expected 4 proprioception values (t, r, ts, rs), got " +
                                std::to_string(proprioception.size()));
  }
  MobileFeatures out;
  out.grid = grid_.Process(bgr);
  out.correlations = kCarpetCells;
  const double half_w = bgr.cols / 2.0, half_h = bgr.rows / 2.0;
  const double goal_u = config_.goal_col_frac * (bgr.cols - 1);
  const double goal_v = config_.goal_row_frac * (bgr.rows - 1);

  bool just_acquired = false;
  if (tracker_.Active()) {
    const SadMatch m = tracker_.Track(bgr);
    out.correlations += tracker_.LastCorrelations();
    if (m.found && StillAnObject(bgr, m.x_px, m.y_px)) {
      out.tracking = true;
      out.target_u = m.x_px;
      out.target_v = m.y_px;
    } else {
      tracker_.Reset();
    }
  }
  if (!out.tracking && !out.grid.targets.empty()) {
    // Acquire: the non-carpet pixels' centroid inside the detected cell of the full image.
    const CarpetCell cell = out.grid.targets.front();
    const double cw = static_cast<double>(bgr.cols) / kCarpetCols;
    const double ch = static_cast<double>(bgr.rows) / kCarpetRows;
    const int x0 = static_cast<int>(cell.col * cw), x1 = static_cast<int>((cell.col + 1) * cw);
    const int y0 = static_cast<int>(cell.row * ch), y1 = static_cast<int>((cell.row + 1) * ch);
    const cv::Vec3d carpet = MeanColour(grid_.Template());
    double su = 0, sv = 0, n = 0;
    for (int y = y0; y < y1; ++y) {
      const auto* row = bgr.ptr<cv::Vec3b>(y);
      for (int x = x0; x < x1; ++x) {
        double d = 0;
        for (int k = 0; k < 3; ++k) d += std::abs(row[x][k] - carpet[k]);
        if (d > config_.object_contrast) {
          su += x;
          sv += y;
          n += 1;
        }
      }
    }
    if (n > 0 && StillAnObject(bgr, su / n, sv / n)) {
      tracker_.Start(bgr, su / n, sv / n);
      out.tracking = true;
      out.target_u = su / n;
      out.target_v = sv / n;
      just_acquired = true;
    }
  }

  out.values.assign(learn::kMobileObservationSize, 0.0F);
  for (int i = 0; i < kCarpetCells; ++i) out.values[i] = static_cast<float>(out.grid.processed[i]);
  for (int i = 0; i < 4; ++i) out.values[learn::kMobileT + i] = static_cast<float>(proprioception[i]);
  if (out.tracking) {
    const double x = (out.target_u - goal_u) / half_w;
    const double y = (out.target_v - goal_v) / half_h;
    out.values[learn::kMobileX] = static_cast<float>(x);
    out.values[learn::kMobileY] = static_cast<float>(y);
    if (have_previous_ && !just_acquired) {
      out.values[learn::kMobileDx] =
          static_cast<float>((x - previous_x_) * learn::kMobilePixelVelocityScale);
      out.values[learn::kMobileDy] =
          static_cast<float>((y - previous_y_) * learn::kMobilePixelVelocityScale);
    }
    out.values[learn::kMobileTracking] = 1.0F;
    have_previous_ = true;
    previous_x_ = x;
    previous_y_ = y;
  } else {
    have_previous_ = false;
  }
  return out;
}

}  // namespace pursuit::perception
