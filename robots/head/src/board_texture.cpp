#include "board_texture.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <random>
#include <tuple>
#include <vector>

#include "bullseye_render.hpp"

namespace pursuit::sim {

namespace {
constexpr uint64_t kBoardSeed = 0x9b0a2d5e11c3f7a1ULL;  // fixed: one board for every episode
constexpr double kPxPerM = 200.0;
constexpr double kHalfWidthM = 2.5;
constexpr double kHalfHeightM = 1.25;
constexpr double kMeanGrey = 128.0;
constexpr int kBlobs = 90;
constexpr int kLines = 40;

// Gaussian noise at a coarse grid, upsampled smoothly to the texture size.
cv::Mat NoiseLayer(cv::Size size, int cell_px, cv::RNG& rng) {
  cv::Mat coarse(std::max(2, size.height / cell_px), std::max(2, size.width / cell_px), CV_32FC1);
  rng.fill(coarse, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat fine;
  cv::resize(coarse, fine, size, 0, 0, cv::INTER_CUBIC);
  return fine;
}
}  // namespace

BoardTexture MakeBoardTexture(const BoardConfig& board, double target_radius_m) {
  BoardTexture tex;
  tex.px_per_m = kPxPerM;
  tex.half_width_m = kHalfWidthM;
  tex.half_height_m = kHalfHeightM;
  const cv::Size size(static_cast<int>(2 * kHalfWidthM * kPxPerM),
                      static_cast<int>(2 * kHalfHeightM * kPxPerM));

  std::mt19937_64 seeder(kBoardSeed);
  cv::RNG rng(seeder());
  cv::Mat texture = NoiseLayer(size, 80, rng) + 0.7 * NoiseLayer(size, 20, rng) +
                    0.4 * NoiseLayer(size, 5, rng);
  // Blobs and strokes give trackable structure at the scale of a few image pixels.
  for (int k = 0; k < kBlobs; ++k) {
    const cv::Point centre(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const cv::Size axes(rng.uniform(4, 40), rng.uniform(4, 40));
    cv::ellipse(texture, centre, axes, rng.uniform(0.0, 180.0), 0.0, 360.0,
                cv::Scalar(rng.uniform(-2.5, 2.5)), cv::FILLED, cv::LINE_AA);
  }
  for (int k = 0; k < kLines; ++k) {
    const cv::Point a(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const cv::Point b(a.x + rng.uniform(-150, 150), a.y + rng.uniform(-150, 150));
    cv::line(texture, a, b, cv::Scalar(rng.uniform(-2.5, 2.5)), rng.uniform(2, 6), cv::LINE_AA);
  }
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 1.5);

  cv::Scalar mean;
  cv::Scalar stddev;
  cv::meanStdDev(texture, mean, stddev);
  const double alpha = stddev[0] > 0.0 ? board.texture_contrast / stddev[0] : 0.0;
  texture.convertTo(tex.image, CV_8UC1, alpha, kMeanGrey - alpha * mean[0]);

  for (double deg : board.target_bearings_deg) {
    const double x = board.distance_m * std::tan(deg * std::numbers::pi / 180.0);
    DrawBullseye(tex.image, (x + kHalfWidthM) * kPxPerM, kHalfHeightM * kPxPerM,
                 target_radius_m * kPxPerM);
  }
  return tex;
}

std::shared_ptr<const BoardTexture> SharedBoardTexture(const BoardConfig& board,
                                                       double target_radius_m) {
  using Key = std::tuple<double, double, std::vector<double>, double>;
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<const BoardTexture>> cache;
  const Key key{board.distance_m, board.texture_contrast, board.target_bearings_deg,
                target_radius_m};
  const std::lock_guard<std::mutex> lock(mutex);
  auto& entry = cache[key];
  if (!entry) entry = std::make_shared<const BoardTexture>(MakeBoardTexture(board, target_radius_m));
  return entry;
}

}  // namespace pursuit::sim
