#include "pursuit/learn/wfnn_config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pursuit/core/errors.hpp"

namespace pursuit::learn {

std::string WfnnUpdateName(WfnnUpdate update) {
  return update == WfnnUpdate::kAdvantage ? "advantage" : "q";
}

std::string WfnnOptimizerName(WfnnOptimizer optimizer) {
  return optimizer == WfnnOptimizer::kAdam ? "adam" : "sgd";
}

WfnnOptimizer ParseWfnnOptimizer(const std::string& name) {
  if (name == "sgd") return WfnnOptimizer::kSgd;
  if (name == "adam") return WfnnOptimizer::kAdam;
  throw core::UsageError("unknown wfnn optimizer '" + name + "'; accepted values are: sgd, adam");
}

WfnnUpdate ParseWfnnUpdate(const std::string& name) {
  if (name == "q") return WfnnUpdate::kQ;
  if (name == "advantage") return WfnnUpdate::kAdvantage;
  throw core::UsageError("unknown wfnn update '" + name + "'; accepted values are: q, advantage");
}

std::vector<std::string> ValidateWfnnConfig(const WfnnConfig& c) {
  std::vector<std::string> problems;
  auto need = [&problems](bool ok, const std::string& what) {
    if (!ok) problems.push_back("wfnn config: " + what);
  };
  auto finite = [](double v) { return std::isfinite(v); };
  need(c.state_size >= 1, "state_size must be >= 1, got " + std::to_string(c.state_size));
  need(c.action_size >= 1, "action_size must be >= 1, got " + std::to_string(c.action_size));
  const auto action_size = static_cast<std::size_t>(std::max(c.action_size, 0));
  const auto state_size = static_cast<std::size_t>(std::max(c.state_size, 0));
  need(c.action_low.size() == action_size && c.action_high.size() == action_size,
       "action_low and action_high need action_size (" + std::to_string(c.action_size) +
           ") values, got " + std::to_string(c.action_low.size()) + " and " +
           std::to_string(c.action_high.size()));
  for (std::size_t i = 0; i < std::min(c.action_low.size(), c.action_high.size()); ++i) {
    need(finite(c.action_low[i]) && finite(c.action_high[i]) && c.action_low[i] < c.action_high[i],
         "action bounds [" + std::to_string(i) + "] must be finite with low < high, got [" +
             std::to_string(c.action_low[i]) + ", " + std::to_string(c.action_high[i]) + "]");
  }
  need(c.state_offset.empty() || c.state_offset.size() == state_size,
       "state_offset needs state_size (" + std::to_string(c.state_size) + ") values or none, got " +
           std::to_string(c.state_offset.size()));
  need(c.state_scale.empty() || c.state_scale.size() == state_size,
       "state_scale needs state_size (" + std::to_string(c.state_size) + ") values or none, got " +
           std::to_string(c.state_scale.size()));
  for (std::size_t i = 0; i < c.state_offset.size(); ++i) {
    need(finite(c.state_offset[i]), "state_offset[" + std::to_string(i) + "] must be finite");
  }
  for (std::size_t i = 0; i < c.state_scale.size(); ++i) {
    // +infinity: an input the learner ignores (WfnnConfig::inputs).
    need((finite(c.state_scale[i]) && c.state_scale[i] != 0.0) ||
             c.state_scale[i] == std::numeric_limits<double>::infinity(),
         "state_scale[" + std::to_string(i) + "] must be finite and non-zero, got " +
             std::to_string(c.state_scale[i]));
  }
  need(c.wires >= 1, "wires must be >= 1, got " + std::to_string(c.wires));
  need(c.hidden >= 1, "hidden must be >= 1, got " + std::to_string(c.hidden));
  need(finite(c.learning_rate) && c.learning_rate > 0.0,
       "learning_rate must be > 0, got " + std::to_string(c.learning_rate));
  need(finite(c.gamma) && c.gamma >= 0.0 && c.gamma < 1.0,
       "gamma must be in [0, 1), got " + std::to_string(c.gamma));
  need(finite(c.smoothing) && c.smoothing >= 0.0,
       "smoothing (c) must be >= 0, got " + std::to_string(c.smoothing));
  need(finite(c.epsilon) && c.epsilon > 0.0,
       "epsilon must be > 0, got " + std::to_string(c.epsilon));
  need(finite(c.control_period_s) && c.control_period_s > 0.0,
       "control_period_s must be > 0, got " + std::to_string(c.control_period_s));
  if (c.update == WfnnUpdate::kAdvantage) {
    const double k = c.AdvantageK();
    need(finite(k) && k > 0.0 && k <= 1.0,
         "advantage k = advantage_k_per_second * control_period_s must be in (0, 1], got " +
             std::to_string(k));
  }
  need(finite(c.exploration_std) && c.exploration_std >= 0.0,
       "exploration_std must be >= 0, got " + std::to_string(c.exploration_std));
  need(c.replay_capacity >= 1,
       "replay_capacity must be >= 1, got " + std::to_string(c.replay_capacity));
  need(c.publish_every >= 1, "publish_every must be >= 1, got " + std::to_string(c.publish_every));
  need(c.target_sync_every >= 0,
       "target_sync_every must be >= 0, got " + std::to_string(c.target_sync_every));
  need(finite(c.td_error_clip) && c.td_error_clip >= 0.0,
       "td_error_clip must be >= 0 (0: no clipping), got " + std::to_string(c.td_error_clip));
  need(!c.double_q || c.target_sync_every > 0,
       "double_q needs a target network (target_sync_every > 0), got target_sync_every " +
           std::to_string(c.target_sync_every));
  return problems;
}

}  // namespace pursuit::learn
