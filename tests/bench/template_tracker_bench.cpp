// Cost of the head's template tracking (moved from the timing printout of the unit test
// TemplateTracker.ReportsWindowVersusFullFrameTiming): a 16x16 bullseye template on a textured,
// noisy 160x120 frame.
//   BM_MatchTemplateWindow48   cv::matchTemplate TM_CCOEFF_NORMED over a 48x48 search window
//   BM_MatchTemplateFrame      the same over the whole 160x120 frame
//   BM_TrackWindow             TemplateTracker::Track with a current target (window search)
//   BM_TrackFullFrame          Reset + Track: re-acquisition over the whole frame
//
//   build/bin/pursuit_tracker_bench

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pursuit/perception/bullseye.hpp"
#include "pursuit/perception/template_tracker.hpp"

namespace {

using pursuit::perception::MakeBullseyeTemplate;
using pursuit::perception::TemplateTracker;
using pursuit::perception::TrackerConfig;

constexpr int kCols = 160;
constexpr int kRows = 120;
constexpr int kTemplatePx = 16;

// A blurred random texture in [70, 190] with the template pasted centred at (80, 60) and
// Gaussian noise of 4 grey levels, like the unit tests' synthetic frames.
cv::Mat Frame() {
  cv::RNG rng(900);
  cv::Mat texture(kRows, kCols, CV_32FC1);
  rng.fill(texture, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 2.0);
  cv::normalize(texture, texture, 70.0, 190.0, cv::NORM_MINMAX);
  cv::Mat frame;
  texture.convertTo(frame, CV_8UC1);
  const cv::Mat templ = MakeBullseyeTemplate(kTemplatePx);
  templ.copyTo(frame(cv::Rect(80 - templ.cols / 2, 60 - templ.rows / 2, templ.cols, templ.rows)));
  cv::Mat noise(frame.size(), CV_32FC1);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 4.0);
  cv::Mat f;
  frame.convertTo(f, CV_32FC1);
  f += noise;
  f.convertTo(frame, CV_8UC1);
  return frame;
}

void MatchTemplate(benchmark::State& state, const cv::Mat& image) {
  const cv::Mat templ = MakeBullseyeTemplate(kTemplatePx);
  cv::Mat result;
  for (auto _ : state) {
    cv::matchTemplate(image, templ, result, cv::TM_CCOEFF_NORMED);
    benchmark::DoNotOptimize(result.data);
  }
}

void BM_MatchTemplateWindow48(benchmark::State& state) {
  const cv::Mat frame = Frame();
  MatchTemplate(state, frame(cv::Rect(56, 36, 48, 48)));
}
BENCHMARK(BM_MatchTemplateWindow48)->Unit(benchmark::kMicrosecond);

void BM_MatchTemplateFrame(benchmark::State& state) {
  const cv::Mat frame = Frame();
  MatchTemplate(state, frame);
}
BENCHMARK(BM_MatchTemplateFrame)->Unit(benchmark::kMicrosecond);

void BM_TrackWindow(benchmark::State& state) {
  const cv::Mat frame = Frame();
  TemplateTracker tracker(MakeBullseyeTemplate(kTemplatePx), TrackerConfig{});
  if (!tracker.Track(frame).found) {
    state.SkipWithError("the target was not acquired");
    return;
  }
  for (auto _ : state) {
    auto r = tracker.Track(frame);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_TrackWindow)->Unit(benchmark::kMicrosecond);

void BM_TrackFullFrame(benchmark::State& state) {
  const cv::Mat frame = Frame();
  TemplateTracker tracker(MakeBullseyeTemplate(kTemplatePx), TrackerConfig{});
  for (auto _ : state) {
    tracker.Reset();
    auto r = tracker.Track(frame);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_TrackFullFrame)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
