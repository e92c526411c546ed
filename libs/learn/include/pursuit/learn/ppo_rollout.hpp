#pragma once
// On-policy rollout storage for PPO and GAE(lambda).
//
// Steps may arrive interleaved from many parallel episodes; each is keyed by its episode id and
// appended to that episode's open segment, so advantages are computed along each episode, never
// across two. A segment ends
//   terminal   -> bootstrap value 0 (the episode really ended),
//   truncated  -> bootstrap with V(next_observation) (cut off by a time limit; required),
//   still open when the batch is used -> bootstrap with V(next_observation) when the last step
//                 carried one, else with the last step's own value (an approximation).
// Baselines PPO1 treats every episode end as terminal; bootstrapping truncation is the only
// intended difference. A step after a segment ended starts a new segment of that episode id.
//
// GAE per segment of n steps with bootstrap value V_n (Baselines add_vtarg_and_adv):
//   delta_t = r_t + gamma V_{t+1} - V_t,   A_t = delta_t + gamma lambda A_{t+1},   A_n = 0
//   R_t = A_t + V_t (the value target).

#include <Eigen/Dense>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace pursuit::learn {

struct PpoStep {
  uint64_t episode_id = 0;
  Eigen::VectorXd observation;  // observation_size, raw (unnormalised)
  Eigen::VectorXd action;       // action_size: the raw Gaussian sample, before clipping
  double reward = 0.0;
  bool terminal = false;   // the episode ended in a terminal state (takes precedence)
  bool truncated = false;  // the episode was cut off: bootstrap from next_observation
  double value = 0.0;      // V(observation) when acting
  double log_prob = 0.0;   // log pi(action | observation) when acting
  // Observation after this step: required when truncated, optional otherwise (it bootstraps a
  // segment that is still open when the batch is used). Empty when unknown.
  Eigen::VectorXd next_observation;
};

enum class PpoSegmentEnd { kOpen, kTerminal, kTruncated };

struct PpoSegment {
  uint64_t episode_id = 0;
  std::vector<int> steps;  // indices into the buffer, in time order
  PpoSegmentEnd end = PpoSegmentEnd::kOpen;
  Eigen::VectorXd next_observation;  // after the last step, if known
};

// Advantages of one segment (arrays of n), see the header comment.
void ComputeGae(const double* rewards, const double* values, int n, double bootstrap_value,
                double gamma, double lambda, double* advantages);

class PpoRolloutBuffer {
 public:
  PpoRolloutBuffer(int observation_size, int action_size, int capacity_hint = 0);

  // Throws std::invalid_argument for wrong sizes, non-finite values, or a truncated step
  // without next_observation.
  void Add(const PpoStep& step);
  void Clear();

  int Size() const { return static_cast<int>(rewards_.size()); }
  int ObservationSize() const { return observation_size_; }
  int ActionSize() const { return action_size_; }
  const std::vector<PpoSegment>& Segments() const { return segments_; }
  // Column-major, one step per column.
  Eigen::Map<const Eigen::MatrixXd> Observations() const {
    return {observations_.data(), observation_size_, Size()};
  }
  Eigen::Map<const Eigen::MatrixXd> Actions() const {
    return {actions_.data(), action_size_, Size()};
  }
  const std::vector<double>& Rewards() const { return rewards_; }
  const std::vector<double>& Values() const { return values_; }
  const std::vector<double>& LogProbs() const { return log_probs_; }

  // Bootstrap value for each segment: 0 when terminal, value_of(next_observation) when the
  // segment has one, else the last step's value. `value_of` maps a raw observation to V.
  template <typename ValueFn>
  std::vector<double> BootstrapValues(ValueFn&& value_of) const {
    std::vector<double> out(segments_.size(), 0.0);
    for (size_t s = 0; s < segments_.size(); ++s) {
      const PpoSegment& seg = segments_[s];
      if (seg.end == PpoSegmentEnd::kTerminal) continue;
      out[s] = seg.next_observation.size() > 0 ? static_cast<double>(value_of(seg.next_observation))
                                               : values_[static_cast<size_t>(seg.steps.back())];
    }
    return out;
  }

  // GAE advantages and value targets for every step (buffer order), given one bootstrap value
  // per segment.
  void ComputeAdvantages(double gamma, double lambda, const std::vector<double>& bootstrap,
                         Eigen::VectorXd& advantages, Eigen::VectorXd& returns) const;

 private:
  int observation_size_;
  int action_size_;
  std::vector<double> observations_;
  std::vector<double> actions_;
  std::vector<double> rewards_;
  std::vector<double> values_;
  std::vector<double> log_probs_;
  std::vector<PpoSegment> segments_;
  std::unordered_map<uint64_t, size_t> open_;  // episode id -> index of its open segment
};

}  // namespace pursuit::learn
