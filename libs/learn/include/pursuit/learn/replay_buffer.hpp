#pragma once
// Experience replay (seed 001 §3.1, after Lin: "experiences are buffered and replayed repeatedly
// as if they are re-experienced"): a bounded ring of transitions. When full, each new transition
// overwrites the oldest. Off-policy learners accept transitions of any behaviour, so a transition
// carries no policy information.
//
// Not synchronised: the owner (e.g. WfnnLearner) guards it.

#include <Eigen/Dense>
#include <cstddef>
#include <random>
#include <vector>

namespace pursuit::learn {

struct ReplayTransition {
  Eigen::VectorXd observation;
  Eigen::VectorXd action;
  double reward = 0.0;
  Eigen::VectorXd next_observation;
  bool terminated = false;  // true: next_observation is terminal, no bootstrap (not a time limit)
};

class ReplayBuffer {
 public:
  // Throws std::invalid_argument for capacity < 1.
  explicit ReplayBuffer(std::size_t capacity);

  void Add(ReplayTransition transition);
  std::size_t Size() const { return items_.size(); }
  std::size_t Capacity() const { return capacity_; }
  bool Empty() const { return items_.empty(); }
  // Storage slot where the next Add() goes once the buffer is full (0 until then wraps).
  std::size_t NextSlot() const { return next_; }
  // Storage order, 0 <= slot < Size(). Not age order once the buffer has wrapped.
  const ReplayTransition& Slot(std::size_t slot) const { return items_.at(slot); }
  // Uniform over stored transitions. Precondition: !Empty().
  const ReplayTransition& Sample(std::mt19937_64& rng) const;
  std::size_t SampleSlot(std::mt19937_64& rng) const;

  // Rebuilds a buffer from its storage (for checkpoints). Throws std::invalid_argument when the
  // slots do not fit the capacity or next_slot.
  static ReplayBuffer FromSlots(std::size_t capacity, std::size_t next_slot,
                                std::vector<ReplayTransition> slots);

 private:
  std::size_t capacity_;
  std::size_t next_ = 0;
  std::vector<ReplayTransition> items_;
};

}  // namespace pursuit::learn
