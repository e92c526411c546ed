#pragma once
// What a service accepts from the domain (issue 15, hostile peers; docs/hostile-peers.md). Any
// participant can write to any topic of an open domain, so every service checks what it is sent
// against what it knows before it uses it: sizes and finite values, that a row belongs to an
// episode attempt it is running and comes in step order, and that no sender can make it keep
// more state than these limits. What it refuses it counts (`pursuit status` shows the counters)
// and drops; it never stops for it. A peer that copies a live episode's ids and sends the next
// step's sample first cannot be told from the real sender: the `secure` DDS profile keeps such
// peers off the domain.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pursuit::services {

// Rows in one SensorBatch or ObservationBatch: more envs than one simulator or one frame batch
// ever has here (64 envs is the most any test or benchmark runs).
inline constexpr size_t kMaxRowsPerBatch = 1024;
// Per-env or per-episode state a service keeps for rows it is sent (a learner's episode
// commands, the attempts a simulator or learner has started): beyond it, the oldest goes.
inline constexpr size_t kMaxTrackedEnvs = 4096;
// Feature extractors a perception keeps, one per episode attempt (the head's holds images, about
// 0.35 MiB): beyond it, one that has taken a single frame goes first, the least recently used.
inline constexpr size_t kMaxExtractors = 256;
// Receivers one process writes to, a topic and a DDS writer each, made on first use: the actors
// a perception answers (the learner and the evaluators), the simulators an actor answers.
inline constexpr size_t kMaxActorRoutes = 64;
inline constexpr size_t kMaxSimulatorRoutes = 256;
// Longest episode, in steps, a transition or a row may claim (2.7 hours of a 10 Hz robot): a
// step number sizes the duplicate ledgers.
inline constexpr uint32_t kMaxEpisodeSteps = 100000;
// Proprioceptive values in a sensor row (the snake sends 16).
inline constexpr size_t kMaxProprioception = 256;
// A simulator slot running another run's episode is taken over by a new run only once it has
// been silent this long (its run is gone): a command for a busy slot is otherwise refused.
inline constexpr double kBusySlotGraceS = 5.0;
// Scenario overrides an episode command may carry (a learner keeps kMaxTrackedEnvs commands).
inline constexpr size_t kMaxScenarioYamlBytes = 64 * 1024;
// Sample batches the episode runner queues for its loop; beyond it, new ones are dropped.
inline constexpr size_t kMaxQueuedBatches = 4096;

// Refusals are logged for the first ten, then every thousandth (`count` is the refusal's number,
// from 1): a flood must not fill the disk with its log.
inline bool LogThisRefusal(uint64_t count) { return count <= 10 || count % 1000 == 0; }

template <typename T>
bool AllFinite(const std::vector<T>& values) {
  for (const T& v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace pursuit::services
