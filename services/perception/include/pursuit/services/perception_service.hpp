#pragma once
// Perception service: SensorBatch -> ObservationBatch, row by row, by each row's robot
// (robots::Robots()): one feature extractor of that robot per env, reset when a new episode
// attempt starts (the head's tracks a template across frames; the snake's reads one image row).
// An extractor belongs to one episode attempt of one run, and takes its rows in step order only:
// a row that repeats or skips a step, or comes from another writer than the attempt's first, is
// dropped and counted, so that nobody else's rows on the topic (sample_limits.hpp) can move the
// extractor's state between two real frames. At most kMaxExtractors are kept.
// The rows of the batches taken at once are answered with one ObservationBatch per simulator and
// actor, on that actor's topic. Each row keeps the step result it came with (its owner reads this
// stream only). Malformed or oversize frames, and frames a robot's extractor cannot use, are
// refused and counted: their row ends the episode with status 3 and the reason. Batches are
// processed in the DDS callback that delivers them: one thread hand-off less per control step.

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "pursuit/core/work_sharing.hpp"

#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/robots/robot.hpp"
#include "pursuit/services/service.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/services/step_order.hpp"
#include "pursuit/services/watch_batches.hpp"
#include "pursuit/transport/routed_writers.hpp"

namespace pursuit::services {

struct PerceptionOptions {
  std::string service_id;
  // The simulators this perception serves, as a glob on their ids ("simulator-hostA-*"); empty:
  // all. With one perception per simulator host, each serves its own host's simulators, and the
  // others' frames are never sent to it (DDS partitions: it does not match their writers).
  std::string simulators;
  robots::PerceptionOptions features;
  // An attempt that has taken no frame for this long is over (stopped by its runner, or its
  // simulator gone: a runner re-runs an attempt silent for its lease, 15 s by default), and its
  // extractor is among the first to make room.
  double attempt_idle_s = 30.0;
  // Threads that track the frames of one take at once, the DDS thread included (1: all on it).
  int extracting_threads = 1;
};

// The status of a row whose frame perception refused.
inline constexpr uint32_t kPerceptionRefused = 3;

// The coordinator's rows are sent at least this often while they flow (watch_batches.hpp): a
// 2 x 2 head pipeline answers a frame batch every 0.3-0.6 ms, so a batch gathers about ten.
inline constexpr double kWatchPeriodS = 0.004;
// With no row for this long the clock that sends late rows ticks every kWatchIdleTickS instead.
inline constexpr double kWatchIdleAfterS = 0.5;
inline constexpr double kWatchIdleTickS = 0.05;
// How long a stopping perception waits for the coordinator to acknowledge its last rows.
inline constexpr double kWatchLastRowsWaitS = 0.5;

class PerceptionService final : public Service {
 public:
  PerceptionService(transport::Participant& participant, PerceptionOptions options);
  void Run() override;

  // Processing of one row: the observation row for it (a refused frame's ends the episode), or
  // none for a row out of its attempt's step order.
  std::optional<msg::ObservationRow> Process(const msg::SensorRow& row, transport::WriterId writer);
  // What its status lists: frames, refusals by reason, and the extractors made (one per attempt,
  // or more where an attempt's state was evicted).
  Counters CountersNow() const;

 private:
  // One episode attempt of one run in one env.
  struct AttemptKey {
    std::string owner;
    uint32_t env_id = 0;
    uint64_t episode_id = 0;
    uint32_t attempt = 0;
    auto operator<=>(const AttemptKey&) const = default;
  };
  struct EnvState {
    const robots::Robot* robot = nullptr;  // of its first frame; with it, its extractor
    std::unique_ptr<robots::FeatureExtractor> extractor;
    StepOrder rows;  // its simulator's writer, which sent its first row, and the next step
    uint64_t last_used = 0;  // tick of its last row, for eviction
    double last_frame_s = 0.0;  // monotonic time of its last row
    uint64_t frames = 0;     // rows taken in step order
    bool finished = false;   // its terminal row was taken: no extractor, refuses later rows
    // The attempt is over: its extractor goes, its step order stays to refuse late repeats.
    void Finish() {
      finished = true;
      extractor.reset();
    }
  };
  // The row's attempt's state (made for a new attempt) when the row is the attempt's next step;
  // nullptr, counted, for a row out of step order.
  EnvState* InStepOrder(const msg::SensorRow& row, transport::WriterId writer);
  // Makes room for one more attempt's state (see kMaxExtractors).
  void Evict();
  // A frameless terminal row (the simulator ended the attempt in an error) that is its attempt's
  // next step from its writer finishes the attempt as a terminal frame does.
  void FinishWithoutFrame(const msg::SensorRow& row, transport::WriterId writer);
  // Extracts the row's features into `out`; false (and `error`) when the frame is refused.
  bool Extract(const msg::SensorRow& row, EnvState& env, msg::ObservationRow& out,
               std::string& error);
  void Refuse(const msg::SensorRow& row, const std::string& error, msg::ObservationRow& out);
  void OnBatches(std::vector<msg::SensorBatch>&& batches,
                 const std::vector<transport::WriterId>& writers);
  // A row of a take, and what became of it.
  struct RowJob {
    const msg::SensorBatch* batch = nullptr;
    const msg::SensorRow* row = nullptr;
    transport::WriterId writer = 0;
    msg::ObservationRow out;
    EnvState* env = nullptr;  // its attempt's state, when its frame is to be tracked
    bool taken = false;       // false: dropped (out of step order, or not its attempt's writer)
  };
  static msg::ObservationRow RowHeader(const msg::SensorRow& row);
  // Whether the rows of a take can be tracked at once: of different attempts, and room for all.
  bool CanExtractAtOnce(const std::vector<RowJob>& jobs) const;
  // Process() for every row of a take, the tracking of their frames on the extracting threads.
  void ExtractAtOnce(std::vector<RowJob>& jobs);

  std::string id_;
  PerceptionOptions options_;
  std::map<AttemptKey, EnvState> envs_;
  uint64_t tick_ = 0;
  std::mutex mutex_;  // callbacks of different transports may overlap
  std::atomic<uint64_t> frames_{0};
  std::atomic<uint64_t> batches_{0};
  std::atomic<uint64_t> refused_{0};
  std::atomic<uint64_t> not_visible_{0};
  std::atomic<uint64_t> out_of_order_{0};
  std::atomic<uint64_t> extractors_made_{0};
  std::atomic<uint64_t> foreign_{0};
  std::atomic<uint64_t> refused_batches_{0};
  std::atomic<uint64_t> refused_routes_{0};
  std::atomic<uint64_t> unsent_watch_batches_{0};
  transport::RoutedWriters<msg::ObservationBatchPubSubType> observations_;
  // The learner's rows again, gathered, for the coordinator (watch_batches.hpp).
  transport::Writer<msg::ObservationBatchPubSubType> watch_writer_;
  WatchBatches watch_;
  transport::Reader<msg::SensorBatchPubSubType> reader_;
  StatusPublisher status_;
  core::WorkSharing extracting_;  // last: its threads stop before anything they may touch goes
};

}  // namespace pursuit::services
