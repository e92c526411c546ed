#include "pursuit/services/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "pursuit/eval/plot.hpp"
#include "pursuit/services/head_trace.hpp"
#include "pursuit/services/snake_trace.hpp"

namespace pursuit::services {

namespace {

const std::vector<std::string> kHeadMetricNames{"success_mean",       "success_std",
                                                "position_bias_px",   "position_std_px",
                                                "velocity_bias_pxps", "velocity_std_pxps",
                                                "lag_s",              "settle_s",
                                                "overshoot_px"};
const std::vector<std::string> kSnakeMetricNames{"success_mean", "success_std", "episodes",
                                                 "repeats", "mean_episode_length", "mean_return"};

bool IsSnakeResult(const nlohmann::json& r) { return r.contains("mean_episode_length"); }

std::string Num(const nlohmann::json& v) {
  if (!v.is_number()) return "-";
  std::ostringstream os;
  os << std::setprecision(3) << v.get<double>();
  return os.str();
}

std::vector<double> Times(size_t n, double dt) {
  std::vector<double> t(n);
  for (size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * dt;
  return t;
}

std::vector<double> Degrees(const std::vector<double>& rad) {
  std::vector<double> out(rad.size());
  for (size_t i = 0; i < rad.size(); ++i) out[i] = rad[i] * 180.0 / M_PI;
  return out;
}

// Three plots per evaluated episode, named <policy>_<scenario>_{error,joint,angles}.png.
std::vector<std::string> PlotTrace(coord::RunDirectory& run, const std::string& stem,
                                   const std::string& title, const eval::HeadTrace& tr) {
  const auto t = Times(tr.x_px.size(), tr.dt);
  std::vector<std::string> files;
  const std::string error_png = stem + "_error.png";
  eval::WritePlotPng(run.File(error_png),
                     {title + ": target error in the image", "time (s)", "px, px/s /10"},
                     {{"position x (px)", t, tr.x_px, {200, 60, 20}},
                      {"velocity dx / 10 (px/s)", t,
                       [&] {
                         std::vector<double> v(tr.dx_pxps);
                         for (auto& x : v) x /= 10.0;
                         return v;
                       }(),
                       {30, 140, 30}}});
  files.push_back(error_png);
  const std::string joint_png = stem + "_joint.png";
  eval::WritePlotPng(run.File(joint_png),
                     {title + ": joint velocity", "time (s)", "deg/s"},
                     {{"commanded", t, Degrees(tr.action), {20, 20, 200}},
                      {"joint velocity", t, Degrees(tr.joint_velocity), {160, 100, 20}}});
  files.push_back(joint_png);
  const std::string angles_png = stem + "_angles.png";
  eval::WritePlotPng(run.File(angles_png), {title + ": pursuit", "time (s)", "deg"},
                     {{"target bearing", t, Degrees(tr.target_bearing), {20, 20, 200}},
                      {"camera angle", t, Degrees(tr.joint_angle), {200, 60, 20}}});
  files.push_back(angles_png);
  return files;
}

std::string SafeName(std::string s) {
  for (auto& c : s) {
    if (c == '/' || c == ' ') c = '-';
  }
  return s;
}

}  // namespace

std::string FormatEvalTable(const nlohmann::json& eval_by_policy) {
  // One table per robot: head and snake results have different metrics.
  std::ostringstream os;
  for (const bool snake : {false, true}) {
    const auto& names = snake ? kSnakeMetricNames : kHeadMetricNames;
    bool header = false;
    for (const auto& [policy, scenarios] : eval_by_policy.items()) {
      for (const auto& [scenario, r] : scenarios.items()) {
        if (IsSnakeResult(r) != snake) continue;
        if (!header) {
          if (os.tellp() > 0) os << "\n";
          os << std::left << std::setw(14) << "policy" << std::setw(13) << "scenario";
          for (const auto& m : names) os << std::setw(12) << m.substr(0, 11);
          os << "\n";
          header = true;
        }
        os << std::setw(14) << policy << std::setw(13) << scenario;
        for (const auto& m : names) os << std::setw(12) << (r.contains(m) ? Num(r[m]) : "-");
        os << "\n";
      }
    }
  }
  return os.str();
}

namespace {
// eval.every's points: the lag (head scenarios) or success rate after each N episodes, plotted
// against environment steps, and when the lag first came within one control period.
void WriteEvalCurve(coord::RunDirectory& run, const nlohmann::json& c, std::ostringstream& md) {
  std::vector<double> steps;
  std::vector<double> lag;
  std::vector<double> success;
  for (const auto& p : c["points"]) {
    if (!p.contains("result")) continue;
    const auto& r = p["result"];
    steps.push_back(p["env_steps"].get<double>());
    lag.push_back(r.value("lag_s", nlohmann::json()).is_number() ? r["lag_s"].get<double>() : NAN);
    success.push_back(r.value("success_mean", nlohmann::json()).is_number()
                          ? r["success_mean"].get<double>()
                          : NAN);
  }
  md << "## Evaluation during training (every " << c.value("every_episodes", 0) << " episodes, "
     << c.value("scenario", "") << ")\n\n";
  if (c.contains("first_lag_within_one_period")) {
    const auto& f = c["first_lag_within_one_period"];
    md << "- lag within one control period (" << Num(c["control_period_s"]) << " s): "
       << (f.is_null() ? std::string("not reached")
                       : "after " + Num(f["env_steps"]) + " steps, " + Num(f["train_s"]) +
                             " s of training")
       << "\n\n";
  }
  if (steps.empty()) return;
  // Lag where the target moves (head/swing); success where it does not (lag is null there).
  const bool head = std::any_of(lag.begin(), lag.end(), [](double v) { return std::isfinite(v); });
  eval::WritePlotPng(run.File("eval_curve.png"),
                     {head ? "lag during training" : "success during training",
                      "environment steps", head ? "lag (s)" : "success rate"},
                     {{head ? "lag" : "success", steps, head ? lag : success, {20, 20, 200}}});
  md << "![evaluation during training](eval_curve.png)\n\n";
}
}  // namespace

void WriteHumanReport(coord::RunDirectory& run, const nlohmann::json& report,
                      const std::vector<std::vector<double>>& curve) {
  std::ostringstream md;
  md << "# " << report.value("experiment", "run") << "\n\n";
  md << "- environment steps: " << report.value("env_steps", 0) << "\n";
  md << "- episodes: " << report.value("episodes", 0) << "\n";
  md << "- wall time: " << Num(report.value("wall_s", nlohmann::json())) << " s\n\n";
  if (!curve.empty()) {
    std::vector<double> x;
    std::vector<double> y;
    for (const auto& row : curve) {
      x.push_back(row[2]);
      y.push_back(row[3]);
    }
    eval::WritePlotPng(run.File("training_reward.png"),
                       {"mean episode reward per batch", "environment steps", "reward"},
                       {{"mean reward", x, y, {200, 60, 20}}});
    md << "## Training\n\n![training reward](training_reward.png)\n\n";
    if (curve.front().size() >= 8) {
      // PPO rows (seed 002 Figs. 5.4, 5.5): episode length of the last 100 episodes and
      // episodes finished per iteration.
      std::vector<double> it;
      std::vector<double> length;
      std::vector<double> per_iteration;
      for (const auto& row : curve) {
        it.push_back(row[0]);
        length.push_back(row[6]);
        per_iteration.push_back(row[7]);
      }
      eval::WritePlotPng(run.File("training_episode_length.png"),
                         {"mean episode length of the last 100 episodes", "iteration", "steps"},
                         {{"mean episode length", it, length, {30, 140, 30}}});
      eval::WritePlotPng(run.File("training_episodes_per_iteration.png"),
                         {"episodes finished per iteration", "iteration", "episodes"},
                         {{"episodes", it, per_iteration, {20, 20, 200}}});
      md << "![episode length](training_episode_length.png)\n"
         << "![episodes per iteration](training_episodes_per_iteration.png)\n\n";
    }
  }
  if (report.contains("eval_curve")) WriteEvalCurve(run, report["eval_curve"], md);
  if (report.contains("eval_by_policy")) {
    md << "## Evaluation\n\n```\n" << FormatEvalTable(report["eval_by_policy"]) << "```\n\n";
    for (const auto& [policy, scenarios] : report["eval_by_policy"].items()) {
      for (const auto& [scenario, r] : scenarios.items()) {
        if (!r.contains("trace") || r["trace"].is_null()) continue;
        const std::string title = policy + " on " + scenario;
        md << "### " << title << " (first episode)\n\n";
        if (IsSnakeResult(r)) {
          const std::string stem = SafeName(policy + "_" + scenario) + "_";
          for (const auto& f : WriteSnakeTraceFiles(run.File(stem), title,
                                                    SnakeTraceFromJson(r["trace"]), 20.0)) {
            const std::string name = std::filesystem::path(f).filename().string();
            md << (name.ends_with(".png") ? "![" + name + "](" + name + ")\n"
                                          : "[video: " + name + "](" + name + ")\n");
          }
          md << "\n";
          continue;
        }
        for (const auto& f :
             PlotTrace(run, SafeName(policy + "_" + scenario), title, TraceFromJson(r["trace"]))) {
          md << "![" << f << "](" << f << ")\n";
        }
        md << "\n";
      }
    }
  }
  run.WriteText("report.md", md.str());
}

}  // namespace pursuit::services
