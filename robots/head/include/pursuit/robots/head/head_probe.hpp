#pragma once
// Implicit-model probes of a head policy (seed 000 Figs. 11, 12): synthetic states fed straight
// to the policy, its one-step joint acceleration compared with the pendulum and static models
// (eval/probe.hpp). Answered by the evaluator for `pursuit probe`, and used by the in-process
// WFNN study; no simulation, no DDS.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "pursuit/learn/policy.hpp"
#include "pursuit/robots/head/head_config.hpp"

namespace pursuit::robots::head {

// "joint-position", "target-position".
const std::vector<std::string>& KnownProbes();

// The probe's curve and fits: probe, x, x_label, acceleration, pendulum, static, r_pendulum,
// rmse_pendulum, r_static, rmse_static (null where undefined). The models are those of
// `swing_scenario` (its pendulum, camera and control rate). Throws core::UsageError naming the
// known probes for an unknown name.
nlohmann::json RunHeadProbe(learn::Policy& policy, const std::string& probe,
                            const sim::HeadScenarioConfig& swing_scenario);

}  // namespace pursuit::robots::head
