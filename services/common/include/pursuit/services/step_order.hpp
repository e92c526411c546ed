#pragma once
// The rule every reader of an episode attempt's rows applies (the runner, perception and the
// learner): one row per step, in step order, all from the writer that sent the attempt's first
// row it took. Each reader keeps one StepOrder per attempt and counts what it refuses in its
// own terms (a repeated row, a skipped step, another writer), so the checks stay separate.

#include <cstdint>

#include "pursuit/transport/reader.hpp"

namespace pursuit::services {

class StepOrder {
 public:
  StepOrder() = default;
  // An attempt whose first row taken may be a later step (perception, started since the
  // attempt began, takes it from there).
  explicit StepOrder(uint32_t first_step) : next_(first_step) {}

  uint32_t Next() const { return next_; }
  bool NothingTaken() const { return next_ == 0 && writer_ == 0; }
  bool IsNext(uint32_t step) const { return step == next_; }
  bool IsRepeat(uint32_t step) const { return step < next_; }
  // From the writer of the rows taken so far (any writer before the first).
  bool FromItsWriter(transport::WriterId writer) const {
    return writer_ == 0 || writer == writer_;
  }
  // The writer of the rows taken so far (0 before the first).
  transport::WriterId Writer() const { return writer_; }
  void Take(uint32_t step, transport::WriterId writer) {
    next_ = step + 1;
    writer_ = writer;
  }
  // No later row is the next one (the learner's attempt that was told to stop).
  void CloseAt(uint32_t past_last_step) { next_ = past_last_step; }

 private:
  uint32_t next_ = 0;
  transport::WriterId writer_ = 0;  // 0: no row taken yet
};

}  // namespace pursuit::services
