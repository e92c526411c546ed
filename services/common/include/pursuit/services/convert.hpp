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

// Largest image a SensorRow may carry (per side), to refuse corrupt or hostile frames.
inline constexpr int kMaxFrameSide = 4096;

// Image and proprioception of a reading into a row (the caller fills the header fields).
void FillSensorRow(const sim::SensorReading& reading, msg::SensorRow& row);

// A view of an image's bytes, or nullopt with `error` saying what is wrong (unknown encoding,
// zero or oversize dimensions, byte count not matching width x height).
std::optional<cv::Mat> ImageView(int width, int height, const std::string& encoding,
                                 const std::vector<uint8_t>& data, std::string& error);
// The row's frame; the image an observation row brought back (record_image rows).
std::optional<cv::Mat> FrameImage(const msg::SensorRow& row, std::string& error);
std::optional<cv::Mat> RecordedImage(const msg::ObservationRow& row, std::string& error);

std::vector<msg::NamedValue> ToMsg(const sim::NamedValues& values);
coord::NamedValues FromMsg(const std::vector<msg::NamedValue>& values);

// An outcome of a step, as the simulator puts it into the next row of its env.
msg::StepResult ToMsg(uint32_t step, const std::vector<double>& action,
                      uint32_t policy_version, const sim::StepOutcome& outcome);
msg::StepResult FailedStep(uint32_t step, uint32_t status, const std::string& detail);

coord::StepObservation FromMsg(const msg::ObservationRow& row);
coord::StepReward FromMsg(const msg::StepResult& result);
coord::StepAction ExecutedAction(const msg::StepResult& result, const std::string& behaviour);
msg::Transition ToMsg(const coord::Transition& transition);

coord::EpisodeKey KeyOf(const msg::ObservationRow& m);

// The policy input for a batch: one row per observation, `size` columns (missing values 0).
learn::Matrix ObservationRows(const std::vector<const msg::ObservationRow*>& batch, int size);
// The action answering `obs`: row `row` of `actions`, stamped with the observation's header.
msg::ActionRow MakeActionRow(const msg::ObservationRow& obs, const learn::Matrix& actions,
                             Eigen::Index row, uint32_t policy_version);

}  // namespace pursuit::services
