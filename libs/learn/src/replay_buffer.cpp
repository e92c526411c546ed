#include "pursuit/learn/replay_buffer.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace pursuit::learn {

ReplayBuffer::ReplayBuffer(std::size_t capacity) : capacity_(capacity) {
  if (capacity < 1) throw std::invalid_argument("ReplayBuffer capacity must be at least 1");
  items_.reserve(std::min<std::size_t>(capacity, 1 << 16));
}

void ReplayBuffer::Add(ReplayTransition transition) {
  if (items_.size() < capacity_) {
    items_.push_back(std::move(transition));
    if (items_.size() == capacity_) next_ = 0;
    return;
  }
  items_[next_] = std::move(transition);
  next_ = (next_ + 1) % capacity_;
}

std::size_t ReplayBuffer::SampleSlot(std::mt19937_64& rng) const {
  if (items_.empty()) throw std::logic_error("ReplayBuffer::Sample on an empty buffer");
  std::uniform_int_distribution<std::size_t> pick(0, items_.size() - 1);
  return pick(rng);
}

const ReplayTransition& ReplayBuffer::Sample(std::mt19937_64& rng) const {
  return items_[SampleSlot(rng)];
}

ReplayBuffer ReplayBuffer::FromSlots(std::size_t capacity, std::size_t next_slot,
                                     std::vector<ReplayTransition> slots) {
  ReplayBuffer buffer(capacity);
  if (slots.size() > capacity || next_slot >= capacity ||
      (slots.size() < capacity && next_slot != 0)) {
    throw std::invalid_argument("ReplayBuffer::FromSlots: " + std::to_string(slots.size()) +
                                " slots and next slot " + std::to_string(next_slot) +
                                " do not fit capacity " + std::to_string(capacity));
  }
  buffer.items_ = std::move(slots);
  buffer.next_ = next_slot;
  return buffer;
}

}  // namespace pursuit::learn
