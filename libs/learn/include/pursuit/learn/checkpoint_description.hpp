#pragma once
// A learner checkpoint that says what it is: the algorithm, the experiment it was trained with
// (its YAML as run, scenario settings included: the head's actuation delay, the snake's control
// mode) and its observation/action spec. The description precedes the learner's own bytes:
//
//   "pursuit-checkpoint 1\n" <length of the JSON in decimal> "\n" <JSON> <learner bytes>
//
// Checkpoints written before descriptions existed (the learner's bytes alone) still load: they
// have no description.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pursuit::learn {

struct CheckpointDescription {
  std::string algorithm;         // a learner's name: "wfnn", "ppo"
  std::string experiment;        // the experiment's name ("" when the learner had none)
  std::string experiment_yaml;   // the experiment as run, after --set overrides ("" when none)
  std::string trained_scenario;  // the scenario it trained on
  int observation_size = 0;
  std::vector<double> action_low;
  std::vector<double> action_high;
};

// The checkpoint bytes: `description`, then `learner_bytes`.
std::string DescribeCheckpoint(const CheckpointDescription& description,
                               const std::string& learner_bytes);

struct DescribedCheckpoint {
  std::optional<CheckpointDescription> description;  // none for a checkpoint without one
  std::string_view learner_bytes;                    // a view into the bytes given
};
// Splits checkpoint bytes. Throws CheckpointFormatError for a description that is cut short or
// not valid JSON.
DescribedCheckpoint SplitCheckpoint(std::string_view bytes);

// The description of the checkpoint file at `path` (none when it has none). Throws
// core::UsageError naming the file when it cannot be read or its description is corrupt.
std::optional<CheckpointDescription> ReadCheckpointDescription(const std::string& path);

}  // namespace pursuit::learn
