#pragma once
// Conversions between message types and library types, one function per direction and type,
// and nowhere else.

#include <opencv2/core.hpp>

#include <optional>
#include <string>

#include "pursuit/coord/transition_assembler.hpp"
#include "pursuit/learn/policy.hpp"
#include "pursuit/msg/control.h"
#include "pursuit/msg/experience.h"
#include "pursuit/sim/env.hpp"

namespace pursuit::services {

// Largest image a SensorFrame may carry (per side), to refuse corrupt or hostile frames.
inline constexpr int kMaxFrameSide = 4096;

// Image and proprioception of a reading into a frame (the caller fills the header fields).
void FillSensorFrame(const sim::SensorReading& reading, msg::SensorFrame& frame);

// A view of the frame's image, or nullopt with `error` saying what is wrong (unknown encoding,
// zero or oversize dimensions, byte count not matching width x height).
std::optional<cv::Mat> FrameImage(const msg::SensorFrame& frame, std::string& error);

std::vector<msg::NamedValue> ToMsg(const sim::NamedValues& values);
coord::NamedValues FromMsg(const std::vector<msg::NamedValue>& values);

coord::StepObservation FromMsg(const msg::Observation& obs);
coord::StepAction FromMsg(const msg::Action& action);
coord::StepReward FromMsg(const msg::Reward& reward);
msg::Transition ToMsg(const coord::Transition& transition);

coord::EpisodeKey KeyOf(const msg::Observation& m);
coord::EpisodeKey KeyOf(const msg::Action& m);
coord::EpisodeKey KeyOf(const msg::Reward& m);

// The policy input for a batch: one row per observation, `size` columns (missing values 0).
learn::Matrix ObservationRows(const std::vector<const msg::Observation*>& batch, int size);
// The action answering `obs`: row `row` of `actions`, stamped with the observation's header.
msg::Action MakeAction(const msg::Observation& obs, const learn::Matrix& actions, Eigen::Index row,
                       const std::string& behaviour, uint32_t policy_version);

}  // namespace pursuit::services
