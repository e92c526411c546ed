#pragma once
// DDS topic names, in one place.

#include <string>

namespace pursuit::services::topics {

inline constexpr const char* kEpisodeCommand = "pursuit/episode_command";
// The hot path (DESIGN.md §4): every simulator's SensorBatch on one topic, read by perception;
// observations on one topic per actor and actions on one topic per simulator (the prefix
// followed by the actor's or the simulator's id), so that nobody receives rows it discards.
inline constexpr const char* kSensorBatch = "pursuit/sensor_batch";
inline constexpr const char* kObservationBatchPrefix = "pursuit/observation_batch/";
inline constexpr const char* kActionBatchPrefix = "pursuit/action_batch/";
// The learner's rows again, for the coordinator's runner, which only watches them: gathered over
// a few milliseconds, so that the watcher is not woken by every frame batch (watch_batches.hpp).
inline constexpr const char* kObservationWatchPrefix = "pursuit/observation_watch/";
inline constexpr const char* kExperience = "pursuit/experience";
inline constexpr const char* kStatus = "pursuit/service_status";
inline constexpr const char* kEvalService = "pursuit/eval";  // request/reply pair
inline constexpr const char* kProbeService = "pursuit/probe";

// The actor name for episodes that any learner hosting the behaviour answers.
inline constexpr const char* kLearnerActor = "learner";

inline std::string ObservationTopic(const std::string& actor) {
  return kObservationBatchPrefix + actor;
}
inline std::string WatchTopic(const std::string& actor) {
  return kObservationWatchPrefix + actor;
}
inline std::string ActionTopic(const std::string& simulator_id) {
  return kActionBatchPrefix + simulator_id;
}

}  // namespace pursuit::services::topics
