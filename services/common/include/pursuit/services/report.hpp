#pragma once
// The human report of a run: plots of the training curve and of each evaluation's first episode
// (target position and velocity error, joint velocity and command, target bearing against camera
// angle, like seed 000's Figs. 5-9), and report.md tying them together with the metrics table.

#include <nlohmann/json.hpp>

#include "pursuit/coord/run_directory.hpp"

namespace pursuit::services {

// Writes the PNG plots and report.md for `report` (report.json's content) into `run`.
void WriteHumanReport(coord::RunDirectory& run, const nlohmann::json& report,
                      const std::vector<std::vector<double>>& curve);

// One line per (policy, scenario) with the head metrics, for terminals.
std::string FormatEvalTable(const nlohmann::json& eval_by_policy);

}  // namespace pursuit::services
