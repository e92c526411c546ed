// Snake top views with OpenCV. The trajectory plot: white canvas, title, a plot box with light
// grid lines at "nice" ticks (1, 2 or 5 times a power of ten, the same step on both axes, ranges
// widened to whole ticks) and one scale in pixels per metre on both axes (equal aspect), tick
// labels, then the target and head paths, the body at the chosen instants, the instant dots with
// their step labels, and a legend in the top-right corner of the box. The tick helpers repeat
// plot.cpp's (kept private there) with the equal-aspect twist.
//
// The video: a cv::VideoWriter opened by extension (snake_view.hpp); each frame is drawn into one
// reused cv::Mat: view panel | sensor panel over a caption strip.

#include "pursuit/robots/snake/snake_view.hpp"

#include "pursuit/eval/plot_text.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace pursuit::eval {
namespace {

using plot_text::kFont;
using plot_text::PutCentred;
using plot_text::PutVertical;
using plot_text::NiceStep;
using plot_text::TickLabel;
constexpr double kTitleScale = 0.6;
constexpr double kLabelScale = 0.5;
constexpr double kTickScale = 0.4;
constexpr int kShift = 4;  // sub-pixel bits for drawing
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kConnector(190, 190, 190);
const cv::Scalar kLegendFrame(160, 160, 160);
const cv::Scalar kJoint(70, 70, 70);
const cv::Scalar kTargetDisc(0, 0, 255);

// Trajectory plot layout.
constexpr int kMarginLeft = 70;
constexpr int kMarginRight = 20;
constexpr int kMarginTop = 40;
constexpr int kMarginBottom = 55;
constexpr int kMaxBoxWidth = 820;
constexpr int kMaxBoxHeight = 620;
constexpr int kMinBoxSide = 300;
constexpr int kTargetTicks = 6;      // on the longer axis
constexpr int kBodyInstants = 6;     // bodies drawn: first step, last step and evenly between
constexpr double kPadM = 0.5;        // data range padding, so bodies and dots clear the box
constexpr double kBodyWidthM = 0.2;  // drawn body width (the link width, seed 002 §4.1.1)

// Video layout.
constexpr double kViewSpanM = 12.0;  // view panel width and height in metres
constexpr double kTargetRadiusM = 0.5;
constexpr int kCaptionPx = 36;
constexpr int kMinPanelPx = 96;
constexpr int kMaxPanelPx = 2048;

bool Finite(const cv::Point2d& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

cv::Point Fixed(cv::Point2d p) {
  return {static_cast<int>(std::lround(p.x * (1 << kShift))),
          static_cast<int>(std::lround(p.y * (1 << kShift)))};
}

cv::Point Round(cv::Point2d p) {
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

void Polyline(cv::Mat& img, const std::vector<cv::Point2d>& px, const cv::Scalar& colour,
              int thickness) {
  std::vector<cv::Point> fixed;
  fixed.reserve(px.size());
  for (const auto& p : px) fixed.push_back(Fixed(p));
  if (fixed.size() == 1) {
    cv::circle(img, fixed.front(), std::max(1, thickness / 2) << kShift, colour, cv::FILLED,
               cv::LINE_AA, kShift);
  } else if (fixed.size() > 1) {
    cv::polylines(img, fixed, false, colour, thickness, cv::LINE_AA, kShift);
  }
}

void Disc(cv::Mat& img, cv::Point2d centre, double radius_px, const cv::Scalar& colour) {
  cv::circle(img, Fixed(centre), static_cast<int>(std::lround(radius_px * (1 << kShift))), colour,
             cv::FILLED, cv::LINE_AA, kShift);
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Empty() const { return !(lo <= hi); }
};

// Widens [lo, hi] by whole steps, split between both sides, until it spans at least `span`.
void WidenTo(double& lo, double& hi, double step, double span) {
  const int add = static_cast<int>(std::ceil((span - (hi - lo)) / step - 1e-9));
  if (add <= 0) return;
  lo -= (add / 2) * step;
  hi += (add - add / 2) * step;
}

// Where the trajectory plot maps the world: whole-tick ranges and one scale for both axes.
struct Frame {
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0, step = 1.0;
  double ppm = 1.0;  // pixels per metre
  cv::Rect box;
  cv::Point2d ToPx(cv::Point2d p) const {
    return {box.x + (p.x - x_lo) * ppm, box.y + box.height - (p.y - y_lo) * ppm};
  }
};

Frame MakeFrame(const std::vector<SnakeViewState>& steps) {
  Range xr;
  Range yr;
  const auto add = [&](const cv::Point2d& p) {
    if (!Finite(p)) return;
    xr.Add(p.x);
    yr.Add(p.y);
  };
  for (const SnakeViewState& s : steps) {
    add(s.target);
    for (const auto& p : s.links) add(p);
  }
  if (xr.Empty()) {
    xr = {0.0, 1.0};
    yr = {0.0, 1.0};
  }
  Frame f;
  const double span = std::max({xr.hi - xr.lo, yr.hi - yr.lo, 1.0}) + 2.0 * kPadM;
  f.step = NiceStep(span, kTargetTicks);
  f.x_lo = std::floor((xr.lo - kPadM) / f.step + 1e-9) * f.step;
  f.x_hi = std::ceil((xr.hi + kPadM) / f.step - 1e-9) * f.step;
  f.y_lo = std::floor((yr.lo - kPadM) / f.step + 1e-9) * f.step;
  f.y_hi = std::ceil((yr.hi + kPadM) / f.step - 1e-9) * f.step;
  f.ppm = std::min(kMaxBoxWidth / (f.x_hi - f.x_lo), kMaxBoxHeight / (f.y_hi - f.y_lo));
  WidenTo(f.x_lo, f.x_hi, f.step, kMinBoxSide / f.ppm);
  WidenTo(f.y_lo, f.y_hi, f.step, kMinBoxSide / f.ppm);
  f.box =
      cv::Rect(kMarginLeft, kMarginTop, static_cast<int>(std::lround((f.x_hi - f.x_lo) * f.ppm)),
               static_cast<int>(std::lround((f.y_hi - f.y_lo) * f.ppm)));
  return f;
}

void DrawAxes(cv::Mat& img, const Frame& f, const std::string& title) {
  const cv::Rect& box = f.box;
  const int nx = static_cast<int>(std::lround((f.x_hi - f.x_lo) / f.step));
  for (int i = 0; i <= nx; ++i) {
    const double v = f.x_lo + i * f.step;
    const int px = static_cast<int>(std::lround(f.ToPx({v, f.y_lo}).x));
    cv::line(img, {px, box.y}, {px, box.y + box.height}, kGrid, 1);
    cv::line(img, {px, box.y + box.height}, {px, box.y + box.height + 5}, kBlack, 1);
    PutCentred(img, TickLabel(v, f.step), {px, box.y + box.height + 19}, kTickScale);
  }
  const int ny = static_cast<int>(std::lround((f.y_hi - f.y_lo) / f.step));
  for (int i = 0; i <= ny; ++i) {
    const double v = f.y_lo + i * f.step;
    const int py = static_cast<int>(std::lround(f.ToPx({f.x_lo, v}).y));
    cv::line(img, {box.x, py}, {box.x + box.width, py}, kGrid, 1);
    cv::line(img, {box.x - 5, py}, {box.x, py}, kBlack, 1);
    const std::string label = TickLabel(v, f.step);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(label, kFont, kTickScale, 1, &baseline);
    cv::putText(img, label, {box.x - 8 - size.width, py + size.height / 2}, kFont, kTickScale,
                kBlack, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {box.x, box.y}, {box.x + box.width, box.y + box.height}, kBlack, 1);
  PutCentred(img, title, {img.cols / 2, kMarginTop - 14}, kTitleScale);
  PutCentred(img, "x (m)", {box.x + box.width / 2, img.rows - 10}, kLabelScale);
  PutVertical(img, "y (m)", {14, box.y + box.height / 2}, kLabelScale);
}

struct LegendEntry {
  std::string name;
  cv::Scalar colour;
  int thickness;
};

void DrawLegend(cv::Mat& img, const cv::Rect& box, const std::vector<LegendEntry>& entries) {
  constexpr int kRow = 18;
  constexpr int kSwatch = 24;
  int text_w = 0;
  for (const auto& e : entries) {
    int baseline = 0;
    text_w = std::max(text_w, cv::getTextSize(e.name, kFont, kTickScale, 1, &baseline).width);
  }
  const int w = kSwatch + text_w + 20;
  const int h = kRow * static_cast<int>(entries.size()) + 8;
  const cv::Rect legend(box.x + box.width - w - 8, box.y + 8, w, h);
  cv::rectangle(img, legend, kWhite, cv::FILLED);
  cv::rectangle(img, legend, kLegendFrame, 1);
  for (size_t i = 0; i < entries.size(); ++i) {
    const int y = legend.y + 4 + kRow * static_cast<int>(i) + kRow / 2;
    cv::line(img, {legend.x + 6, y}, {legend.x + 6 + kSwatch, y}, entries[i].colour,
             entries[i].thickness, cv::LINE_AA);
    cv::putText(img, entries[i].name, {legend.x + 12 + kSwatch, y + 5}, kFont, kTickScale, kBlack,
                1, cv::LINE_AA);
  }
}

// The body as a thick polyline through the link centres with the joints' midpoints dotted and
// the head as a disc in the head path's colour. `to_px` maps world to pixels.
template <typename ToPx>
void DrawBody(cv::Mat& img, const std::vector<cv::Point2d>& links, double ppm, const ToPx& to_px) {
  std::vector<cv::Point2d> px;
  for (const auto& p : links) {
    if (Finite(p)) px.push_back(to_px(p));
  }
  if (px.empty()) return;
  const int thickness = std::max(2, static_cast<int>(std::lround(kBodyWidthM * ppm)));
  Polyline(img, px, kSnakeBodyBgr, thickness);
  if (thickness >= 5) {
    for (size_t k = 1; k < px.size(); ++k) {
      Disc(img, (px[k - 1] + px[k]) * 0.5, 0.2 * thickness, kJoint);
    }
  }
  Disc(img, px.front(), std::max(3.0, 0.6 * thickness), kSnakeHeadPathBgr);
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

cv::Mat RenderSnakeTrajectory(const std::vector<SnakeViewState>& steps, const std::string& title) {
  const Frame f = MakeFrame(steps);
  cv::Mat img(f.box.height + kMarginTop + kMarginBottom + 1,
              f.box.width + kMarginLeft + kMarginRight + 1, CV_8UC3, kWhite);
  DrawAxes(img, f, title);
  const auto to_px = [&](cv::Point2d p) { return f.ToPx(p); };

  // Paths, each broken at non-finite points.
  const auto path = [&](auto&& point_of, const cv::Scalar& colour) {
    std::vector<cv::Point2d> run;
    for (const SnakeViewState& s : steps) {
      const std::pair<bool, cv::Point2d> p = point_of(s);
      if (p.first && Finite(p.second)) {
        run.push_back(to_px(p.second));
      } else {
        Polyline(img, run, colour, 2);
        run.clear();
      }
    }
    Polyline(img, run, colour, 2);
  };
  path([](const SnakeViewState& s) { return std::pair{true, s.target}; }, kSnakeTargetPathBgr);
  path(
      [](const SnakeViewState& s) {
        return s.links.empty() ? std::pair{false, cv::Point2d()} : std::pair{true, s.links[0]};
      },
      kSnakeHeadPathBgr);

  // Bodies and the instant dots (Fig. 5.8: where the head was when the target was there).
  std::vector<size_t> instants;
  if (!steps.empty()) {
    const size_t n = std::min<size_t>(kBodyInstants, steps.size());
    for (size_t j = 0; j < n; ++j) {
      instants.push_back(n == 1
                             ? 0
                             : static_cast<size_t>(std::lround(
                                   static_cast<double>(j) * static_cast<double>(steps.size() - 1) /
                                   static_cast<double>(n - 1))));
    }
  }
  for (size_t i : instants) DrawBody(img, steps[i].links, f.ppm, to_px);
  for (size_t i : instants) {
    const SnakeViewState& s = steps[i];
    const bool has_head = !s.links.empty() && Finite(s.links[0]);
    if (has_head && Finite(s.target)) {
      cv::line(img, Fixed(to_px(s.links[0])), Fixed(to_px(s.target)), kConnector, 1, cv::LINE_AA,
               kShift);
    }
    if (has_head) Disc(img, to_px(s.links[0]), 4.0, kSnakeHeadPathBgr);
    if (Finite(s.target)) {
      const cv::Point2d t = to_px(s.target);
      Disc(img, t, 4.0, kSnakeTargetPathBgr);
      cv::putText(img, std::to_string(i), Round(t + cv::Point2d(6, -6)), kFont, kTickScale, kBlack,
                  1, cv::LINE_AA);
    }
  }

  const std::string every =
      instants.size() > 1 ? " (every " + std::to_string(instants[1] - instants[0]) + " steps)" : "";
  std::vector<LegendEntry> legend = {{"target", kSnakeTargetPathBgr, 2}};
  if (std::any_of(steps.begin(), steps.end(),
                  [](const SnakeViewState& s) { return !s.links.empty(); })) {
    legend.push_back({"head", kSnakeHeadPathBgr, 2});
    legend.push_back({"body" + every, kSnakeBodyBgr, 5});
  }
  DrawLegend(img, f.box, legend);
  return img;
}

void WriteSnakeTrajectoryPlot(const std::string& path, const std::vector<SnakeViewState>& steps,
                              const std::string& title) {
  const cv::Mat img = RenderSnakeTrajectory(steps, title);
  bool ok = false;
  std::string reason;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    reason = std::string(": ") + e.what();
  }
  if (!ok)
    throw std::runtime_error("WriteSnakeTrajectoryPlot: cannot write '" + path + "'" + reason);
}

struct SnakeVideoWriter::Impl {
  std::string path;
  double fps = 20.0;
  int panel = 360;
  int frames = 0;
  bool closed = false;
  cv::VideoWriter writer;
  cv::Mat frame;
  std::vector<cv::Point2d> head_path;
  std::vector<cv::Point2d> target_path;

  void DrawView(cv::Mat view, const SnakeViewState& s) const {
    view.setTo(kWhite);
    const cv::Point2d centre = !s.links.empty() && Finite(s.links[0]) ? s.links[0]
                               : Finite(s.target)                     ? s.target
                                                                      : cv::Point2d(0, 0);
    const double ppm = panel / kViewSpanM;
    const double half = panel / 2.0;
    const auto to_px = [&](cv::Point2d p) {
      return cv::Point2d(half + (p.x - centre.x) * ppm, half - (p.y - centre.y) * ppm);
    };
    // 1 m grid, fixed to the world so it shows the motion.
    const double half_m = kViewSpanM / 2.0;
    for (double g = std::ceil(centre.x - half_m); g <= centre.x + half_m; g += 1.0) {
      const int px = static_cast<int>(std::lround(to_px({g, centre.y}).x));
      cv::line(view, {px, 0}, {px, panel - 1}, kGrid, 1);
    }
    for (double g = std::ceil(centre.y - half_m); g <= centre.y + half_m; g += 1.0) {
      const int py = static_cast<int>(std::lround(to_px({centre.x, g}).y));
      cv::line(view, {0, py}, {panel - 1, py}, kGrid, 1);
    }
    // Paths so far.
    const auto draw_path = [&](const std::vector<cv::Point2d>& world, const cv::Scalar& colour) {
      std::vector<cv::Point2d> run;
      for (const auto& p : world) {
        if (Finite(p)) {
          run.push_back(to_px(p));
        } else {
          Polyline(view, run, colour, 2);
          run.clear();
        }
      }
      Polyline(view, run, colour, 2);
    };
    draw_path(target_path, kSnakeTargetPathBgr);
    draw_path(head_path, kSnakeHeadPathBgr);
    DrawBody(view, s.links, ppm, to_px);
    // Target: a red disc, or an arrow at the edge towards it when out of view.
    if (Finite(s.target)) {
      const cv::Point2d t = to_px(s.target);
      const double r = kTargetRadiusM * ppm;
      const double margin = 14.0;
      if (t.x >= -r && t.x <= panel + r && t.y >= -r && t.y <= panel + r) {
        Disc(view, t, r, kTargetDisc);
      } else {
        const cv::Point2d d = t - cv::Point2d(half, half);
        const double reach = (half - margin) / std::max(std::abs(d.x), std::abs(d.y));
        const cv::Point2d tip = cv::Point2d(half, half) + d * reach;
        const cv::Point2d tail = tip - d * (30.0 / std::hypot(d.x, d.y));
        cv::arrowedLine(view, Round(tail), Round(tip), kTargetDisc, 3, cv::LINE_AA, 0, 0.4);
      }
    }
    // Scale bar: 1 m.
    const int bar = static_cast<int>(std::lround(ppm));
    cv::line(view, {10, panel - 12}, {10 + bar, panel - 12}, kBlack, 2);
    cv::putText(view, "1 m", {14 + bar, panel - 8}, kFont, kTickScale, kBlack, 1, cv::LINE_AA);
  }

  static void DrawSensor(cv::Mat panel_img, const cv::Mat& sensor) {
    panel_img.setTo(kBlack);
    if (sensor.empty()) return;
    cv::Mat bgr;
    if (sensor.type() == CV_8UC1) {
      cv::cvtColor(sensor, bgr, cv::COLOR_GRAY2BGR);
    } else {
      bgr = sensor;
    }
    const int side = panel_img.cols;
    const double fit =
        std::min(static_cast<double>(side) / bgr.cols, static_cast<double>(side) / bgr.rows);
    const double scale = fit >= 1.0 ? std::floor(fit) : fit;  // whole pixels when scaling up
    const int w = std::max(1, static_cast<int>(std::lround(bgr.cols * scale)));
    const int h = std::max(1, static_cast<int>(std::lround(bgr.rows * scale)));
    cv::Mat scaled;
    cv::resize(bgr, scaled, {w, h}, 0, 0, cv::INTER_NEAREST);
    scaled.copyTo(panel_img(cv::Rect((side - w) / 2, (panel_img.rows - h) / 2, w, h)));
  }
};

SnakeVideoWriter::SnakeVideoWriter(const std::string& path, double fps, int panel_px)
    : impl_(std::make_unique<Impl>()) {
  if (!(std::isfinite(fps) && fps > 0.0)) {
    throw std::invalid_argument("SnakeVideoWriter: fps must be > 0 for '" + path + "', got " +
                                std::to_string(fps));
  }
  if (panel_px < kMinPanelPx || panel_px > kMaxPanelPx) {
    throw std::invalid_argument("SnakeVideoWriter: panel_px must be in [" +
                                std::to_string(kMinPanelPx) + ", " + std::to_string(kMaxPanelPx) +
                                "] for '" + path + "', got " + std::to_string(panel_px));
  }
  Impl& m = *impl_;
  m.path = path;
  m.fps = fps;
  m.panel = panel_px;
  m.frame = cv::Mat(panel_px + kCaptionPx, 2 * panel_px, CV_8UC3, kWhite);
  const cv::Size size = m.frame.size();
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  const int mjpg = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  const int codec = ext == ".mp4" ? cv::VideoWriter::fourcc('m', 'p', '4', 'v') : mjpg;
  std::string reason;
  const auto open = [&](int api) {
    try {
      m.writer.open(path, api, codec, fps, size, true);
    } catch (const cv::Exception& e) {
      reason = std::string(": ") + e.what();
    }
    return m.writer.isOpened();
  };
  if (!open(cv::CAP_FFMPEG) && ext == ".avi") open(cv::CAP_OPENCV_MJPEG);
  if (!m.writer.isOpened()) {
    throw std::runtime_error("SnakeVideoWriter: cannot open '" + path + "' for writing (" +
                             (codec == mjpg ? "MJPG" : "mp4v") + ", tried FFmpeg" +
                             (ext == ".avi" ? " and OpenCV's MJPEG writer" : "") + ")" + reason);
  }
}

SnakeVideoWriter::~SnakeVideoWriter() {
  try {
    Close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw
  }
}

void SnakeVideoWriter::AddFrame(const SnakeViewState& state, const cv::Mat& sensor_bgr) {
  Impl& m = *impl_;
  if (m.closed) {
    throw std::logic_error("SnakeVideoWriter::AddFrame: '" + m.path + "' is already closed");
  }
  if (!sensor_bgr.empty() && sensor_bgr.type() != CV_8UC3 && sensor_bgr.type() != CV_8UC1) {
    throw std::invalid_argument(
        "SnakeVideoWriter::AddFrame: sensor image must be CV_8UC3 or "
        "CV_8UC1, got type " +
        std::to_string(sensor_bgr.type()));
  }
  if (!state.links.empty()) m.head_path.push_back(state.links[0]);
  m.target_path.push_back(state.target);

  m.frame.setTo(kWhite);
  m.DrawView(m.frame(cv::Rect(0, 0, m.panel, m.panel)), state);
  Impl::DrawSensor(m.frame(cv::Rect(m.panel, 0, m.panel, m.panel)), sensor_bgr);
  cv::line(m.frame, {m.panel, 0}, {m.panel, m.panel - 1}, kBlack, 1);

  // Caption.
  char text[160];
  const double t = m.frames / m.fps;
  if (!state.links.empty() && Finite(state.links[0]) && Finite(state.target)) {
    const double d =
        std::hypot(state.target.x - state.links[0].x, state.target.y - state.links[0].y);
    std::snprintf(text, sizeof(text), "step %d   t = %.2f s   d = %.2f m", m.frames, t, d);
  } else {
    std::snprintf(text, sizeof(text), "step %d   t = %.2f s", m.frames, t);
  }
  const int baseline_y = m.panel + kCaptionPx / 2 + 6;
  cv::putText(m.frame, text, {10, baseline_y}, kFont, 0.55, kBlack, 1, cv::LINE_AA);
  if (!sensor_bgr.empty()) {
    std::snprintf(text, sizeof(text), "sensor %dx%d", sensor_bgr.cols, sensor_bgr.rows);
    cv::putText(m.frame, text, {m.panel + 10, baseline_y}, kFont, 0.55, kBlack, 1, cv::LINE_AA);
  }
  m.writer.write(m.frame);
  ++m.frames;
}

void SnakeVideoWriter::Close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;
  m.writer.release();
}

int SnakeVideoWriter::Frames() const { return impl_->frames; }

cv::Size SnakeVideoWriter::FrameSize() const { return impl_->frame.size(); }

}  // namespace pursuit::eval
