#pragma once
// The human report of a run: plots of the training curve and of each evaluation's first episode
// (target position and velocity error, joint velocity and command, target bearing against camera
// angle, like seed 000's Figs. 5-9), and report.md tying them together with the metrics table.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "pursuit/coord/run_directory.hpp"

namespace pursuit::services {

// Writes the PNG plots and report.md for `report` (report.json's content) into `run`.
void WriteHumanReport(coord::RunDirectory& run, const nlohmann::json& report,
                      const std::vector<std::vector<double>>& curve);

// One table per robot, one line per (policy, scenario) with that robot's metrics under their
// whole names, for terminals.
std::string FormatEvalTable(const nlohmann::json& eval_by_policy);

// A metric at 3 significant digits; "unmeasured" for null (e.g. a lag where nothing moved).
std::string FormatMetric(const nlohmann::json& value);
// "name value, ..." of the metrics the scenario's robot tabulates, for logs.
std::string FormatMetrics(const nlohmann::json& result, const std::string& scenario);

}  // namespace pursuit::services
