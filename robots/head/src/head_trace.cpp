#include "pursuit/robots/head/head_trace.hpp"

#include "pursuit/coord/transition_assembler.hpp"

namespace pursuit::robots::head {

eval::HeadTrace MakeHeadTrace(const coord::CompletedEpisode& episode, double dt) {
  eval::HeadTrace t;
  t.dt = dt;
  const size_t n = episode.rewards.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& obs = episode.observations[i + 1];
    const auto& truth = episode.rewards[i].ground_truth;
    const auto f = [&](size_t k) { return k < obs.features.size() ? obs.features[k] : 0.0F; };
    t.joint_angle.push_back(f(0));
    t.joint_velocity.push_back(f(1));
    t.x_px.push_back(f(2));
    t.dx_pxps.push_back(f(3));
    t.visible.push_back(obs.visible ? 1 : 0);
    t.action.push_back(episode.transitions[i].action.empty() ? 0.0
                                                             : episode.transitions[i].action[0]);
    t.target_bearing.push_back(coord::Lookup(truth, "target_bearing_rad", 0.0));
    t.true_x_px.push_back(coord::Lookup(truth, "target_x_px", 0.0));
    t.in_view.push_back(coord::Lookup(truth, "in_view", 0.0) > 0.5 ? 1 : 0);
  }
  return t;
}

nlohmann::json TraceToJson(const eval::HeadTrace& t) {
  return {{"dt", t.dt},
          {"x_px", t.x_px},
          {"dx_pxps", t.dx_pxps},
          {"visible", t.visible},
          {"joint_angle", t.joint_angle},
          {"joint_velocity", t.joint_velocity},
          {"action", t.action},
          {"target_bearing", t.target_bearing},
          {"true_x_px", t.true_x_px},
          {"in_view", t.in_view}};
}

eval::HeadTrace TraceFromJson(const nlohmann::json& j) {
  eval::HeadTrace t;
  t.dt = j.at("dt").get<double>();
  t.x_px = j.at("x_px").get<std::vector<double>>();
  t.dx_pxps = j.at("dx_pxps").get<std::vector<double>>();
  t.visible = j.at("visible").get<std::vector<uint8_t>>();
  t.joint_angle = j.at("joint_angle").get<std::vector<double>>();
  t.joint_velocity = j.at("joint_velocity").get<std::vector<double>>();
  t.action = j.at("action").get<std::vector<double>>();
  t.target_bearing = j.at("target_bearing").get<std::vector<double>>();
  t.true_x_px = j.at("true_x_px").get<std::vector<double>>();
  t.in_view = j.at("in_view").get<std::vector<uint8_t>>();
  return t;
}

}  // namespace pursuit::robots::head
