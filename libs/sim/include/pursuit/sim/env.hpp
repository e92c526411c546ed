#pragma once
// The simulator service's view of any robot world: reset with a seed, step with an action vector,
// read the camera image, proprioception, reward terms and ground truth. The head, the snake and
// the mobile robot implement it.

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace pursuit::sim {

using NamedValues = std::vector<std::pair<std::string, double>>;

// What the robot senses after a reset or a step.
struct SensorReading {
  cv::Mat image;                       // rendered camera image (CV_8UC1 grey for the head)
  std::vector<double> proprioception;  // robot-specific, documented by each Env
  double time_s = 0.0;                 // simulated time since reset
  int step = 0;                        // control steps since reset
};

// Result of one control step.
struct StepOutcome {
  double reward = 0.0;      // weighted sum of `terms`
  NamedValues terms;        // each weighted reward term, in a fixed order per Env
  bool terminated = false;  // the task ended (failure or success) before the step limit
  bool truncated = false;   // the step limit was reached
  bool success = false;     // scenario-specific success flag at the end of an episode
  // The action the robot executed, where it differs from the one commanded beyond clipping (the
  // mobile robot's infra-red veto replaces it); empty otherwise. Transitions store this one.
  std::vector<double> executed_action;
};

class Env {
 public:
  virtual ~Env() = default;
  // Starts a new episode; all randomness of the episode derives from `seed`.
  virtual void Reset(uint64_t seed) = 0;
  // Advances one control step. Precondition (checked by the caller, asserted here with
  // std::invalid_argument): action.size() == ActionSize() and every value finite.
  virtual StepOutcome Step(std::span<const double> action) = 0;
  virtual const SensorReading& Reading() const = 0;
  // Quantities only a simulator knows, for evaluation (never given to the policy).
  virtual NamedValues GroundTruth() const = 0;
  virtual int ActionSize() const = 0;
  virtual int MaxSteps() const = 0;
  virtual double ControlPeriod() const = 0;
};

}  // namespace pursuit::sim
