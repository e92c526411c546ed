#pragma once
// Turns one finished head episode (observations, actions, rewards with ground truth) into the
// per-step trace the head metrics are computed from. Step t of the trace is the state after
// action t: observation t+1 and the ground truth carried by reward t.

#include <nlohmann/json.hpp>

#include "pursuit/coord/transition_assembler.hpp"
#include "pursuit/robots/head/head_metrics.hpp"

namespace pursuit::robots::head {

eval::HeadTrace MakeHeadTrace(const coord::CompletedEpisode& episode, double dt);
nlohmann::json TraceToJson(const eval::HeadTrace& trace);
eval::HeadTrace TraceFromJson(const nlohmann::json& json);

}  // namespace pursuit::robots::head
