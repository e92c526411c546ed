#pragma once
// Randomness is derived, never shared: every episode's generator is seeded from (run seed,
// episode id, stream), so results do not depend on which worker ran the episode.

#include <cstdint>
#include <random>

namespace pursuit::core {

// SplitMix64 finaliser: a cheap, well-mixed hash of 64-bit words.
uint64_t Mix64(uint64_t x);

// Seed for a stream of episode `episode_id` in a run seeded with `run_seed`. `stream` separates
// independent uses inside one episode (scenario draw, image noise, exploration...).
uint64_t EpisodeSeed(uint64_t run_seed, uint64_t episode_id, uint64_t stream = 0);

inline std::mt19937_64 EpisodeRng(uint64_t run_seed, uint64_t episode_id, uint64_t stream = 0) {
  return std::mt19937_64(EpisodeSeed(run_seed, episode_id, stream));
}

}  // namespace pursuit::core
