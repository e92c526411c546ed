// Line plots with OpenCV: white canvas, title, axes box with light grid lines at "nice" ticks
// (1, 2 or 5 times a power of ten, about five per axis, range widened to whole ticks), tick
// labels, axis labels (the y label rotated), one anti-aliased polyline per series broken at
// non-finite points, and a legend in the top-right corner of the axes.

#include "pursuit/eval/plot.hpp"

#include "pursuit/eval/plot_text.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace pursuit::eval {
namespace {

using plot_text::kFont;
using plot_text::PutCentred;
using plot_text::PutVertical;
using plot_text::TickLabel;
constexpr double kTitleScale = 0.6;
constexpr double kLabelScale = 0.5;
constexpr double kTickScale = 0.4;
constexpr int kMarginLeft = 80;
constexpr int kMarginRight = 20;
constexpr int kMarginTop = 40;
constexpr int kMarginBottom = 55;
constexpr int kMinWidth = kMarginLeft + kMarginRight + 60;
constexpr int kMinHeight = kMarginTop + kMarginBottom + 40;
constexpr int kTargetTicks = 5;
constexpr int kShift = 4;  // sub-pixel bits for drawing
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kWhite(255, 255, 255);

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

struct Axis {
  double lo = 0.0;
  double hi = 1.0;
  double step = 0.2;
};

double NiceStep(double span) { return plot_text::NiceStep(span, kTargetTicks); }

// Widens an empty or degenerate range, then snaps it outwards to whole ticks.
Axis MakeAxis(Range r) {
  if (!(r.lo <= r.hi)) {
    r.lo = 0.0;
    r.hi = 1.0;
  }
  if (r.hi - r.lo <= 1e-12 * std::max(1.0, std::abs(r.lo))) {
    const double pad = std::abs(r.lo) > 1e-300 ? 0.1 * std::abs(r.lo) : 1.0;
    r.lo -= pad;
    r.hi += pad;
  }
  Axis a;
  a.step = NiceStep(r.hi - r.lo);
  a.lo = std::floor(r.lo / a.step + 1e-9) * a.step;
  a.hi = std::ceil(r.hi / a.step - 1e-9) * a.step;
  if (a.hi <= a.lo) a.hi = a.lo + a.step;
  return a;
}

}  // namespace

cv::Mat RenderPlot(const PlotSpec& spec, const std::vector<Series>& series) {
  if (spec.width < kMinWidth || spec.height < kMinHeight) {
    throw std::invalid_argument("RenderPlot: plot '" + spec.title + "' is " +
                                std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                                ", at least " + std::to_string(kMinWidth) + "x" +
                                std::to_string(kMinHeight) + " is needed");
  }
  Range xr;
  Range yr;
  for (const Series& s : series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("RenderPlot: series '" + s.name + "' has " +
                                  std::to_string(s.x.size()) + " x values and " +
                                  std::to_string(s.y.size()) + " y values");
    }
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xr.Add(s.x[i]);
      yr.Add(s.y[i]);
    }
  }
  const Axis xa = MakeAxis(xr);
  const Axis ya = MakeAxis(yr);

  cv::Mat img(spec.height, spec.width, CV_8UC3, kWhite);
  const cv::Rect box(kMarginLeft, kMarginTop, spec.width - kMarginLeft - kMarginRight,
                     spec.height - kMarginTop - kMarginBottom);
  const auto to_px = [&](double x, double y) {
    const double px = box.x + (x - xa.lo) / (xa.hi - xa.lo) * (box.width - 1);
    const double py = box.y + box.height - 1 - (y - ya.lo) / (ya.hi - ya.lo) * (box.height - 1);
    return cv::Point2d(px, py);
  };
  const auto fixed = [](cv::Point2d p) {
    return cv::Point(static_cast<int>(std::lround(p.x * (1 << kShift))),
                     static_cast<int>(std::lround(p.y * (1 << kShift))));
  };

  // Grid, ticks and tick labels.
  const int nx = static_cast<int>(std::lround((xa.hi - xa.lo) / xa.step));
  for (int i = 0; i <= nx; ++i) {
    const double v = xa.lo + i * xa.step;
    const int px = static_cast<int>(std::lround(to_px(v, ya.lo).x));
    cv::line(img, {px, box.y}, {px, box.y + box.height - 1}, kGrid, 1);
    cv::line(img, {px, box.y + box.height - 1}, {px, box.y + box.height + 4}, kBlack, 1);
    PutCentred(img, TickLabel(v, xa.step), {px, box.y + box.height + 18}, kTickScale);
  }
  const int ny = static_cast<int>(std::lround((ya.hi - ya.lo) / ya.step));
  for (int i = 0; i <= ny; ++i) {
    const double v = ya.lo + i * ya.step;
    const int py = static_cast<int>(std::lround(to_px(xa.lo, v).y));
    cv::line(img, {box.x, py}, {box.x + box.width - 1, py}, kGrid, 1);
    cv::line(img, {box.x - 5, py}, {box.x, py}, kBlack, 1);
    const std::string label = TickLabel(v, ya.step);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(label, kFont, kTickScale, 1, &baseline);
    cv::putText(img, label, {box.x - 8 - size.width, py + size.height / 2}, kFont, kTickScale,
                kBlack, 1, cv::LINE_AA);
  }
  cv::rectangle(img, box, kBlack, 1);

  // Title and axis labels.
  PutCentred(img, spec.title, {spec.width / 2, kMarginTop - 14}, kTitleScale);
  PutCentred(img, spec.x_label, {box.x + box.width / 2, spec.height - 10}, kLabelScale);
  PutVertical(img, spec.y_label, {14, box.y + box.height / 2}, kLabelScale);

  // Series: one polyline per run of finite points.
  for (const Series& s : series) {
    std::vector<std::vector<cv::Point>> runs(1);
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        if (!runs.back().empty()) runs.emplace_back();
        continue;
      }
      runs.back().push_back(fixed(to_px(s.x[i], s.y[i])));
    }
    for (const auto& run : runs) {
      if (run.size() == 1) {
        cv::circle(img, run.front(), 2 << kShift, s.color, cv::FILLED, cv::LINE_AA, kShift);
      } else if (run.size() > 1) {
        cv::polylines(img, run, false, s.color, 2, cv::LINE_AA, kShift);
      }
    }
  }

  // Legend: a coloured line and the name per named series.
  std::vector<const Series*> named;
  for (const Series& s : series) {
    if (!s.name.empty()) named.push_back(&s);
  }
  if (!named.empty()) {
    constexpr int kRow = 18;
    constexpr int kSwatch = 24;
    int text_w = 0;
    for (const Series* s : named) {
      int baseline = 0;
      text_w = std::max(text_w, cv::getTextSize(s->name, kFont, kTickScale, 1, &baseline).width);
    }
    const int w = kSwatch + text_w + 20;
    const int h = kRow * static_cast<int>(named.size()) + 8;
    const cv::Rect legend(box.x + box.width - w - 8, box.y + 8, w, h);
    cv::rectangle(img, legend, kWhite, cv::FILLED);
    cv::rectangle(img, legend, cv::Scalar(160, 160, 160), 1);
    for (size_t i = 0; i < named.size(); ++i) {
      const int y = legend.y + 4 + kRow * static_cast<int>(i) + kRow / 2;
      cv::line(img, {legend.x + 6, y}, {legend.x + 6 + kSwatch, y}, named[i]->color, 2,
               cv::LINE_AA);
      cv::putText(img, named[i]->name, {legend.x + 12 + kSwatch, y + 5}, kFont, kTickScale,
                  kBlack, 1, cv::LINE_AA);
    }
  }
  return img;
}

void WritePlotPng(const std::string& path, const PlotSpec& spec,
                  const std::vector<Series>& series) {
  const cv::Mat img = RenderPlot(spec, series);
  bool ok = false;
  std::string reason;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    reason = std::string(": ") + e.what();
  }
  if (!ok) throw std::runtime_error("WritePlotPng: cannot write '" + path + "'" + reason);
}

}  // namespace pursuit::eval
