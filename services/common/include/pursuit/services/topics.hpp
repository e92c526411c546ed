#pragma once
// DDS topic names, in one place.

namespace pursuit::services::topics {

inline constexpr const char* kEpisodeCommand = "pursuit/episode_command";
inline constexpr const char* kSensorFrame = "pursuit/sensor_frame";
inline constexpr const char* kObservation = "pursuit/observation";
inline constexpr const char* kAction = "pursuit/action";
inline constexpr const char* kReward = "pursuit/reward";
inline constexpr const char* kExperience = "pursuit/experience";
inline constexpr const char* kStatus = "pursuit/service_status";
inline constexpr const char* kEvalService = "pursuit/eval";  // request/reply pair
inline constexpr const char* kProbeService = "pursuit/probe";

// The actor name for episodes that any learner hosting the behaviour answers.
inline constexpr const char* kLearnerActor = "learner";

}  // namespace pursuit::services::topics
