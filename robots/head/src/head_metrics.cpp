// Seed 000's per-episode head metrics. Decisions not fixed by the header:
//  - All non-empty vectors of the trace must have x_px's length (std::invalid_argument
//    otherwise); joint_velocity and action are not used here and may be empty.
//  - success needs ground truth: with in_view or true_x_px empty, or zero steps, it is false.
//  - Bias and std (population) are over visible steps; NaN when no step is visible.
//  - lag_s is computed for every episode whose target bearing moves, static (jumping) targets
//    included: it is NaN only when the bearing or the joint angle is constant.
//  - A jump is a step t >= 1 with |bearing[t] - bearing[t-1]| > jump_threshold_rad; its segment
//    runs from t to the next jump (exclusive) or the end. Step t is the first one whose x can
//    show the new target position.
//  - Settle time: (s - t) * dt for the first step s of the first run of settle_hold_steps
//    consecutive visible steps with |x| <= settle_band_px inside the segment; the segment's
//    duration when there is none.
//  - Overshoot: the error the jump created is the first visible x in the segment outside the
//    settle band; overshoot is the largest excursion of x past zero with the opposite sign over
//    the segment's visible steps (0 if it never crosses, or if no x left the band).
//  - settle_s and overshoot_px are means over jumps; NaN without jumps.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "pursuit/robots/head/head_metrics.hpp"

namespace pursuit::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename T>
void CheckLength(const std::vector<T>& v, size_t n, const char* name) {
  if (!v.empty() && v.size() != n) {
    throw std::invalid_argument(std::string("HeadTrace.") + name + " has " +
                                std::to_string(v.size()) + " entries, x_px has " +
                                std::to_string(n));
  }
}

struct MeanStd {
  double mean = kNaN;
  double std_dev = kNaN;
};

MeanStd VisibleMeanStd(const std::vector<double>& v, const std::vector<uint8_t>& visible) {
  double sum = 0.0;
  double sum_sq = 0.0;
  size_t count = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!visible[i]) continue;
    sum += v[i];
    ++count;
  }
  if (count == 0) return {};
  const double mean = sum / static_cast<double>(count);
  for (size_t i = 0; i < v.size(); ++i) {
    if (visible[i]) sum_sq += (v[i] - mean) * (v[i] - mean);
  }
  return {mean, std::sqrt(sum_sq / static_cast<double>(count))};
}

}  // namespace

HeadMetrics ComputeHeadMetrics(const HeadTrace& trace, const HeadMetricOptions& options) {
  const size_t n = trace.x_px.size();
  CheckLength(trace.dx_pxps, n, "dx_pxps");
  CheckLength(trace.visible, n, "visible");
  CheckLength(trace.joint_angle, n, "joint_angle");
  CheckLength(trace.joint_velocity, n, "joint_velocity");
  CheckLength(trace.action, n, "action");
  CheckLength(trace.target_bearing, n, "target_bearing");
  CheckLength(trace.true_x_px, n, "true_x_px");
  CheckLength(trace.in_view, n, "in_view");
  // Without a visibility record nothing is known to be visible.
  const std::vector<uint8_t> visible =
      trace.visible.empty() ? std::vector<uint8_t>(n, 0) : trace.visible;

  HeadMetrics m;
  m.steps = static_cast<int>(n);

  m.success = n > 0 && !trace.in_view.empty() && !trace.true_x_px.empty();
  for (size_t t = 0; m.success && t < n; ++t) {
    m.success = trace.in_view[t] && visible[t] &&
                std::abs(trace.x_px[t] - trace.true_x_px[t]) <= options.track_tolerance_px;
  }

  const MeanStd position = VisibleMeanStd(trace.x_px, visible);
  m.position_bias_px = position.mean;
  m.position_std_px = position.std_dev;
  if (trace.dx_pxps.empty()) {
    m.velocity_bias_pxps = kNaN;
    m.velocity_std_pxps = kNaN;
  } else {
    const MeanStd velocity = VisibleMeanStd(trace.dx_pxps, visible);
    m.velocity_bias_pxps = velocity.mean;
    m.velocity_std_pxps = velocity.std_dev;
  }

  m.lag_s = (trace.target_bearing.empty() || trace.joint_angle.empty())
                ? kNaN
                : EstimateLagSeconds(trace.target_bearing, trace.joint_angle, trace.dt,
                                     options.max_lag_s);

  std::vector<size_t> jumps;
  for (size_t t = 1; t < trace.target_bearing.size(); ++t) {
    if (std::abs(trace.target_bearing[t] - trace.target_bearing[t - 1]) >
        options.jump_threshold_rad) {
      jumps.push_back(t);
    }
  }
  if (jumps.empty()) {
    m.settle_s = kNaN;
    m.overshoot_px = kNaN;
    return m;
  }
  const size_t hold = static_cast<size_t>(std::max(1, options.settle_hold_steps));
  double settle_sum = 0.0;
  double overshoot_sum = 0.0;
  for (size_t j = 0; j < jumps.size(); ++j) {
    const size_t begin = jumps[j];
    const size_t end = j + 1 < jumps.size() ? jumps[j + 1] : n;

    size_t settled_at = end;
    size_t run = 0;
    for (size_t t = begin; t < end; ++t) {
      if (visible[t] && std::abs(trace.x_px[t]) <= options.settle_band_px) {
        if (++run == hold) {
          settled_at = t + 1 - hold;
          break;
        }
      } else {
        run = 0;
      }
    }
    settle_sum += static_cast<double>(settled_at - begin) * trace.dt;

    double initial_sign = 0.0;
    for (size_t t = begin; t < end && initial_sign == 0.0; ++t) {
      if (visible[t] && std::abs(trace.x_px[t]) > options.settle_band_px) {
        initial_sign = trace.x_px[t] > 0.0 ? 1.0 : -1.0;
      }
    }
    double overshoot = 0.0;
    if (initial_sign != 0.0) {
      for (size_t t = begin; t < end; ++t) {
        if (visible[t]) overshoot = std::max(overshoot, -initial_sign * trace.x_px[t]);
      }
    }
    overshoot_sum += overshoot;
  }
  m.settle_s = settle_sum / static_cast<double>(jumps.size());
  m.overshoot_px = overshoot_sum / static_cast<double>(jumps.size());
  return m;
}

}  // namespace pursuit::eval
