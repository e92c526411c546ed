#include "pursuit/services/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "pursuit/eval/plot.hpp"
#include "pursuit/robots/registry.hpp"

namespace pursuit::services {

namespace {

// The robot whose results `scenario` holds (null for a scenario no robot registers).
const robots::Robot* RobotOf(const std::string& scenario) {
  return robots::Robots().FindForScenario(scenario);
}

std::string SafeName(std::string s) {
  for (auto& c : s) {
    if (c == '/' || c == ' ') c = '-';
  }
  return s;
}

}  // namespace

std::string FormatMetric(const nlohmann::json& value) {
  if (value.is_null()) return "unmeasured";
  if (!value.is_number()) return "-";
  if (value.is_number_integer()) return value.dump();
  const double v = value.get<double>();
  std::ostringstream os;
  if (std::abs(v) >= 1000.0) {
    os << std::fixed << std::setprecision(0) << v;  // 1024, not 1.02e+03
  } else {
    os << std::setprecision(3) << v;
  }
  return os.str();
}

std::string FormatMetrics(const nlohmann::json& result, const std::string& scenario) {
  std::string out;
  const robots::Robot* robot = RobotOf(scenario);
  if (robot == nullptr) return out;
  for (const auto& m : robot->TableColumns()) {
    if (!result.contains(m)) continue;
    if (!out.empty()) out += ", ";
    out += m + " " + FormatMetric(result[m]);
  }
  return out;
}

std::string FormatEvalTable(const nlohmann::json& eval_by_policy) {
  // One table per robot, in registration order: each robot has its own metrics. Columns carry
  // whole metric names, each as wide as its name or its widest value.
  std::ostringstream os;
  for (const auto& robot : robots::Robots().All()) {
    const auto names = robot->TableColumns();
    std::vector<std::vector<std::string>> rows;
    for (const auto& [policy, scenarios] : eval_by_policy.items()) {
      for (const auto& [scenario, r] : scenarios.items()) {
        if (RobotOf(scenario) != robot.get()) continue;
        std::vector<std::string> row{policy, scenario};
        for (const auto& m : names) row.push_back(r.contains(m) ? FormatMetric(r[m]) : "-");
        rows.push_back(std::move(row));
      }
    }
    if (rows.empty()) continue;
    std::vector<std::string> header{"policy", "scenario"};
    header.insert(header.end(), names.begin(), names.end());
    std::vector<size_t> width(header.size());
    for (size_t c = 0; c < header.size(); ++c) {
      width[c] = header[c].size();
      for (const auto& row : rows) width[c] = std::max(width[c], row[c].size());
    }
    const auto print = [&](const std::vector<std::string>& row) {
      for (size_t c = 0; c < row.size(); ++c) {
        os << std::left << std::setw(static_cast<int>(width[c] + 2)) << row[c];
      }
      os << "\n";
    };
    if (os.tellp() > 0) os << "\n";
    print(header);
    for (const auto& row : rows) print(row);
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
    md << "- lag within one control period (" << FormatMetric(c["control_period_s"]) << " s): "
       << (f.is_null() ? std::string("not reached")
                       : "after " + FormatMetric(f["env_steps"]) + " steps, " +
                             FormatMetric(f["train_s"]) + " s of training")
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
// training_figures: each figure's mean per bin of training episodes (exploration included),
// against the episodes done by the bin's end, one plot per figure.
void WriteTrainingFigures(coord::RunDirectory& run, const nlohmann::json& f,
                          std::ostringstream& md) {
  const auto& bins = f["bins"];
  if (bins.empty() || f["names"].empty()) return;
  md << "## Training episodes (means over " << bins.size()
     << " consecutive bins, exploration included; every episode in episodes.csv)\n\n";
  for (const auto& name : f["names"]) {
    const std::string n = name.get<std::string>();
    std::vector<double> x;
    std::vector<double> y;
    for (const auto& b : bins) {
      x.push_back(b["last_episode"].get<double>() + 1.0);
      y.push_back(b[n].get<double>());
    }
    const std::string file = "training_" + n + ".png";
    eval::WritePlotPng(run.File(file), {n + " during training", "episodes", n},
                       {{n, x, y, {30, 30, 190}}});
    md << "![" << n << "](" << file << ")\n";
  }
  md << "\n";
}
}  // namespace

void WriteHumanReport(coord::RunDirectory& run, const nlohmann::json& report,
                      const std::vector<std::vector<double>>& curve) {
  std::ostringstream md;
  md << "# " << report.value("experiment", "run") << "\n\n";
  md << "- environment steps: " << report.value("env_steps", 0) << "\n";
  md << "- episodes: " << report.value("episodes", 0) << "\n";
  md << "- wall time: " << FormatMetric(report.value("wall_s", nlohmann::json())) << " s\n\n";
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
  if (report.contains("training_figures")) WriteTrainingFigures(run, report["training_figures"], md);
  if (report.contains("eval_curve")) WriteEvalCurve(run, report["eval_curve"], md);
  if (report.contains("eval_by_policy")) {
    md << "## Evaluation\n\n";
    if (report.contains("best_checkpoint") && report["best_checkpoint"].is_object()) {
      const auto& best = report["best_checkpoint"];
      md << "The trained behaviour is evaluated from its best checkpoint (eval.keep_best): the one "
         << "after " << best.value("episodes", 0) << " episodes, success "
         << FormatMetric(best["score"]) << " on the held-out episodes of the curve.\n\n";
    }
    md << "```\n" << FormatEvalTable(report["eval_by_policy"]) << "```\n\n";
    for (const auto& [policy, scenarios] : report["eval_by_policy"].items()) {
      for (const auto& [scenario, r] : scenarios.items()) {
        if (!r.contains("trace") || r["trace"].is_null()) continue;
        const robots::Robot* robot = RobotOf(scenario);
        if (robot == nullptr) continue;
        const std::string title = policy + " on " + scenario;
        md << "### " << title << " (first episode)\n\n";
        const std::string prefix = run.File(SafeName(policy + "_" + scenario) + "_");
        for (const auto& f : robot->WriteTraceFiles(prefix, title, r["trace"])) {
          const std::string name = std::filesystem::path(f).filename().string();
          md << (name.ends_with(".png") ? "![" + name + "](" + name + ")\n"
                                        : "[video: " + name + "](" + name + ")\n");
        }
        md << "\n";
      }
    }
  }
  run.WriteText("report.md", md.str());
}

}  // namespace pursuit::services
