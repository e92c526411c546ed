#include "pursuit/core/seeding.hpp"

namespace pursuit::core {

uint64_t Mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27U)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31U);
}

uint64_t EpisodeSeed(uint64_t run_seed, uint64_t episode_id, uint64_t stream) {
  return Mix64(Mix64(Mix64(run_seed) ^ episode_id) ^ (stream * 0x632be59bd9b4e019ULL));
}

}  // namespace pursuit::core
