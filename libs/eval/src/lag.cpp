// Pursuit lag by normalised cross-correlation (seed 000 Figs. 6-9: the camera angle trails the
// target bearing).
//
// Both signals are mean-removed over their common length n. For each integer lag k the
// correlation is normalised over the overlapping part only,
//   r(k) = sum_t a[t] b[t+k] / sqrt(sum_t a[t]^2 * sum_t b[t+k]^2),  t = 0 .. n-1-k,
// so long lags are not penalised for their shorter overlap. The best k in [0, K],
// K = min(round(max_lag_s / dt), n - 2), is refined by the vertex of the parabola through
// r(k-1), r(k), r(k+1) (r(-1) is used at k = 0, so a lag just above 0 is still resolved), and the
// result is clamped to [0, K] steps and to max_lag_s (round() may put K half a step beyond it).

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "pursuit/eval/lag.hpp"

namespace pursuit::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A signal whose spread is below this fraction of its magnitude (or below this absolute value
// for signals near 0) counts as constant.
constexpr double kConstantTolerance = 1e-9;

// Normalised correlation of a[t] with b[t+k] over the overlap; k may be negative. NaN when the
// overlap is shorter than 2 samples or either part has no energy.
double Correlation(const std::vector<double>& a, const std::vector<double>& b, int k) {
  const int n = static_cast<int>(a.size());
  const int t0 = std::max(0, -k);
  const int t1 = std::min(n, n - k);  // exclusive
  if (t1 - t0 < 2) return kNaN;
  double ab = 0.0;
  double aa = 0.0;
  double bb = 0.0;
  for (int t = t0; t < t1; ++t) {
    ab += a[t] * b[t + k];
    aa += a[t] * a[t];
    bb += b[t + k] * b[t + k];
  }
  if (aa <= 0.0 || bb <= 0.0) return kNaN;
  return ab / std::sqrt(aa * bb);
}

// Mean-removed copy, or empty when the signal is constant or not finite.
std::vector<double> Centred(std::span<const double> x) {
  double mean = 0.0;
  double max_abs = 0.0;
  for (double v : x) {
    if (!std::isfinite(v)) return {};
    mean += v;
    max_abs = std::max(max_abs, std::abs(v));
  }
  mean /= static_cast<double>(x.size());
  std::vector<double> out(x.size());
  double ss = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    out[i] = x[i] - mean;
    ss += out[i] * out[i];
  }
  const double std_dev = std::sqrt(ss / static_cast<double>(x.size()));
  if (std_dev <= kConstantTolerance * std::max(1.0, max_abs)) return {};
  return out;
}

}  // namespace

double EstimateLagSeconds(std::span<const double> leader, std::span<const double> follower,
                          double dt, double max_lag_s) {
  const size_t n = std::min(leader.size(), follower.size());
  if (n < 3 || !(dt > 0.0) || !(max_lag_s >= 0.0)) return kNaN;
  const std::vector<double> a = Centred(leader.first(n));
  const std::vector<double> b = Centred(follower.first(n));
  if (a.empty() || b.empty()) return kNaN;

  const int max_k = std::min(static_cast<int>(std::lround(max_lag_s / dt)), static_cast<int>(n) - 2);
  int best_k = -1;
  double best_r = -std::numeric_limits<double>::infinity();
  std::vector<double> r(static_cast<size_t>(max_k) + 3, kNaN);  // r[k + 1] for k in [-1, K+1]
  for (int k = -1; k <= max_k + 1; ++k) {
    r[static_cast<size_t>(k + 1)] = Correlation(a, b, k);
  }
  for (int k = 0; k <= max_k; ++k) {
    const double v = r[static_cast<size_t>(k + 1)];
    if (std::isfinite(v) && v > best_r) {
      best_r = v;
      best_k = k;
    }
  }
  if (best_k < 0) return kNaN;

  double lag_steps = best_k;
  const double left = r[static_cast<size_t>(best_k)];
  const double right = r[static_cast<size_t>(best_k + 2)];
  if (std::isfinite(left) && std::isfinite(right)) {
    const double denom = left - 2.0 * best_r + right;
    if (denom < 0.0) lag_steps += std::clamp(0.5 * (left - right) / denom, -0.5, 0.5);
  }
  lag_steps = std::clamp(lag_steps, 0.0, static_cast<double>(max_k));
  return std::min(lag_steps * dt, max_lag_s);
}

}  // namespace pursuit::eval
