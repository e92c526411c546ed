#pragma once
// The actor's side of the batched hot path (DESIGN.md §4): the rows of ObservationBatches an
// actor (learner or evaluator) answers, each with where its action goes, and the ActionBatches
// of one answering pass, one per simulator, each written to that simulator's topic only.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/transport/reader.hpp"
#include "pursuit/transport/routed_writers.hpp"

namespace pursuit::services {

struct PendingObservation {
  std::string simulator_id;
  int64_t frame_publish_ns = 0;
  msg::ObservationRow row;
  double received_s = 0.0;  // when it began to wait for its episode's command (0: not yet)
  transport::WriterId writer = 0;  // who sent it (0: not known)
};

// The rows of `batch` that ask for an action (not terminal, with features).
void AppendRowsToAnswer(const msg::ObservationBatch& batch, std::vector<PendingObservation>& out,
                        transport::WriterId writer = 0);

class ActionBatches {
 public:
  using Writers = transport::RoutedWriters<msg::ActionBatchPubSubType>;
  explicit ActionBatches(Writers& writers) : writers_(writers) {}

  void Add(const PendingObservation& answered, msg::ActionRow action);
  // Writes one ActionBatch per simulator with the rows added since the last Send; returns the
  // number of rows written.
  size_t Send();
  // Rows not written: their simulator would have been a route beyond the writers' limit.
  size_t Refused() const { return refused_; }

 private:
  Writers& writers_;
  std::map<std::string, msg::ActionBatch> batches_;
  size_t refused_ = 0;
};

}  // namespace pursuit::services
