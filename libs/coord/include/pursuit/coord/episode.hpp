#pragma once
// An episode to run, independent of where it runs: its seed comes from (run seed, episode id)
// so the same run seed gives the same episodes however many simulators there are.

#include <cstdint>
#include <string>

namespace pursuit::coord {

struct EpisodeSpec {
  uint64_t episode_id = 0;
  uint64_t seed = 0;
  std::string scenario;       // e.g. head/swing
  std::string scenario_yaml;  // overrides of the scenario defaults
  std::string behaviour;      // acting policy
  bool record_images = false;  // its sensor images come back with its observations (traces)
};

// Identifies one try of an episode; samples of another attempt are stale.
struct EpisodeKey {
  uint64_t episode_id = 0;
  uint32_t attempt = 0;
  auto operator<=>(const EpisodeKey&) const = default;
};

}  // namespace pursuit::coord
