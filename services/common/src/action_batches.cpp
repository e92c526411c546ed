#include "pursuit/services/action_batches.hpp"

#include <algorithm>

namespace pursuit::services {

void AppendRowsToAnswer(const msg::ObservationBatch& batch, std::vector<PendingObservation>& out,
                        transport::WriterId writer) {
  for (const auto& row : batch.rows()) {
    if (row.terminal() || !row.has_features()) continue;
    out.push_back({batch.simulator_id(), batch.frame_publish_ns(), row, 0.0, writer});
  }
}

void ActionBatches::Add(const PendingObservation& answered, msg::ActionRow action) {
  msg::ActionBatch& batch = batches_[answered.simulator_id];
  batch.simulator_id(answered.simulator_id);
  // The latency measured is the oldest frame's among the rows answered together.
  if (batch.rows().empty() || answered.frame_publish_ns < batch.frame_publish_ns()) {
    batch.frame_publish_ns(answered.frame_publish_ns);
  }
  batch.rows().push_back(std::move(action));
}

size_t ActionBatches::Send() {
  size_t rows = 0;
  for (auto& [simulator, batch] : batches_) {
    if (writers_.Write(simulator, batch)) {
      rows += batch.rows().size();
    } else {
      refused_ += batch.rows().size();
    }
  }
  batches_.clear();
  return rows;
}

}  // namespace pursuit::services
