#include "pursuit/coord/run_ledger.hpp"

#include <algorithm>
#include <stdexcept>

namespace pursuit::coord {

uint64_t RunLedger::NextEpisodeId() const {
  uint64_t next = 0;
  for (const auto& [episode, r] : returns) next = std::max(next, episode + 1);
  for (const auto f : failed) next = std::max(next, f + 1);
  return next;
}

nlohmann::json RunLedger::ToJson(double wall_time_unix) const {
  nlohmann::json episodes = nlohmann::json::array();
  for (const auto& [episode, r] : returns) {
    const auto length = lengths.find(episode);
    episodes.push_back({episode, r, length == lengths.end() ? 0 : length->second});
  }
  return {{"format", kFormat},
          {"experiment", experiment},
          {"seed", seed},
          {"behaviour", behaviour},
          {"episodes_planned", episodes_planned},
          {"episodes_done", episodes_done},
          {"episodes_committed", returns.size()},
          {"next_episode_id", NextEpisodeId()},
          {"episodes", episodes},
          {"failed", failed},
          {"env_steps", env_steps},
          {"transitions_published", transitions_published},
          {"metrics_rows", metrics_rows},
          {"streamed_steps", streamed_steps},
          {"batch_reward", batch_reward},
          {"batch_episodes", batch_episodes},
          {"train_s", train_s},
          {"resumed", resumed},
          {"wall_time_unix", wall_time_unix}};
}

RunLedger RunLedger::FromJson(const nlohmann::json& j) {
  if (!j.is_object() || j.value("format", 0) != kFormat) {
    throw std::invalid_argument(
        "format " + (j.is_object() ? j.value("format", nlohmann::json()).dump() : j.dump()) +
        ", expected " + std::to_string(kFormat));
  }
  const auto field = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key)) throw std::invalid_argument(std::string(key) + ": missing");
    return j.at(key);
  };
  RunLedger l;
  try {
    l.experiment = j.value("experiment", "");
    l.seed = field("seed").get<uint64_t>();
    l.behaviour = j.value("behaviour", "");
    l.episodes_planned = j.value("episodes_planned", 0);
    for (const auto& e : field("episodes")) {
      const auto episode = e.at(0).get<uint64_t>();
      l.returns[episode] = e.at(1).get<double>();
      l.lengths[episode] = e.at(2).get<uint64_t>();
    }
    for (const auto& f : field("failed")) l.failed.push_back(f.get<uint64_t>());
    l.episodes_done = field("episodes_done").get<uint64_t>();
    l.env_steps = field("env_steps").get<uint64_t>();
    l.transitions_published = field("transitions_published").get<uint64_t>();
    l.metrics_rows = field("metrics_rows").get<int>();
    l.streamed_steps = j.value("streamed_steps", uint64_t{0});  // absent before PPO resumed
    l.batch_reward = field("batch_reward").get<double>();
    l.batch_episodes = field("batch_episodes").get<int>();
    l.train_s = field("train_s").get<double>();
    l.resumed = j.value("resumed", nlohmann::json::array());
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(e.what());
  }
  return l;
}

}  // namespace pursuit::coord
