#include "pursuit/services/perception_service.hpp"

#include <algorithm>
#include <chrono>
#include <set>
#include <thread>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/eviction.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/sample_limits.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

namespace {
// The simulators whose frames this perception takes: each simulator also publishes its frames in
// a DDS partition named after its id (simulator_service.cpp), and partitions match by glob.
std::vector<std::string> SimulatorPartitions(const std::string& simulators) {
  if (simulators.empty()) return {};
  return {simulators};
}
}  // namespace

PerceptionService::PerceptionService(transport::Participant& participant,
                                     PerceptionOptions options)
    : id_(options.service_id.empty() ? MakeServiceId("perception") : options.service_id),
      options_(std::move(options)),
      observations_(participant, topics::kObservationBatchPrefix, kMaxActorRoutes),
      watch_writer_(participant, topics::WatchTopic(topics::kLearnerActor),
                    transport::Purpose::kRouted),
      watch_(topics::kLearnerActor, kWatchPeriodS, kMaxRowsPerBatch,
             [this](const msg::ObservationBatch& b) {
               if (!watch_writer_.Write(b)) ++unsent_watch_batches_;
             }),
      reader_(participant, topics::kSensorBatch, transport::Purpose::kBatch,
              [this](std::vector<msg::SensorBatch>&& b, std::vector<transport::WriterId>&& w) {
                OnBatches(std::move(b), w);
              },
              SimulatorPartitions(options_.simulators)),
      status_(participant, ServiceIdentity{id_, "perception", 0},
              [this] { return CountersNow(); }),
      extracting_(std::max(1, options_.extracting_threads)) {
  // The learner's route is read by the learner and by the coordinator, which only watches: made
  // now, its writer has matched both before the first episode (see RoutedWriters).
  observations_.Open(topics::kLearnerActor);
}

Counters PerceptionService::CountersNow() const {
  return {{"frames", static_cast<double>(frames_.load())},
          {"batches", static_cast<double>(batches_.load())},
          {"refused_frames", static_cast<double>(refused_.load())},
          {"not_visible", static_cast<double>(not_visible_.load())},
          {"out_of_order_frames", static_cast<double>(out_of_order_.load())},
          {"foreign_frames", static_cast<double>(foreign_.load())},
          {"refused_batches", static_cast<double>(refused_batches_.load())},
          {"refused_routes", static_cast<double>(refused_routes_.load())},
          {"extractors_made", static_cast<double>(extractors_made_.load())},
          {"unsent_watch_batches", static_cast<double>(unsent_watch_batches_.load())}};
}

void PerceptionService::Refuse(const msg::SensorRow& row, const std::string& error,
                               msg::ObservationRow& out) {
  if (LogThisRefusal(++refused_)) {
    core::Logger("perception")
        ->warn("refusing frame of env {} episode {} step {}: {}", row.env_id(), row.episode_id(),
             row.step(), error);
  }
  out.has_features(false);
  out.features().clear();
  out.terminal(true);
  out.result(FailedStep(row.step(), kPerceptionRefused, "perception refused the frame: " + error));
}

bool PerceptionService::Extract(const msg::SensorRow& row, EnvState& env,
                                msg::ObservationRow& out, std::string& error) {
  const auto image = FrameImage(row, error);
  if (!image) return false;
  // Frames of a robot this process does not know (or of none) are refused, and so is a row of
  // another robot than the attempt's first.
  const robots::Robot* robot = robots::Robots().Find(row.robot());
  if (robot == nullptr) {
    error = "robot '" + row.robot() + "' is not known; accepted: " +
            core::JoinNames(robots::Robots().RobotNames());
    return false;
  }
  if (env.robot != nullptr && env.robot != robot) {
    error = "robot '" + row.robot() + "' in an episode of robot '" + env.robot->Name() + "'";
    return false;
  }
  if (row.proprioception().size() > kMaxProprioception || !AllFinite(row.proprioception())) {
    error = "proprioception must be at most " + std::to_string(kMaxProprioception) +
            " finite values; got " + std::to_string(row.proprioception().size()) +
            (AllFinite(row.proprioception()) ? "" : " with NaN/inf");
    return false;
  }
  if (env.robot == nullptr) {
    env.robot = robot;
    env.extractor = robot->MakeFeatureExtractor(options_.features);
    ++extractors_made_;
  }
  robots::Features features;
  if (!env.extractor->Process(*image, row.proprioception(), features, error)) return false;
  ++frames_;
  if (!features.visible) ++not_visible_;
  out.has_features(true);
  out.visible(features.visible);
  out.features(std::move(features.values));
  if (row.record_image()) {
    out.image_width(row.width());
    out.image_height(row.height());
    out.image_encoding(row.encoding());
    out.image(row.data());
  }
  return true;
}

void PerceptionService::Evict() {
  // Finished attempts go first: they only remember their last step, to refuse a late repeat.
  // Without that, once kMaxExtractors attempts had run, the live attempts were the newcomers
  // below and evicted one another at every step, each frame with a fresh extractor (a mobile/servo
  // run with eval.every=4 lost its tracking from episode 44 on, 2026-12-22). Attempts that ended
  // without a terminal frame (stopped) go with them once idle for attempt_idle_s.
  // Then newcomers: a real episode's attempt takes a frame every control step; a sender that
  // floods new attempts leaves one frame in each. Then the least recently used.
  const double idle_before = core::MonotonicSeconds() - options_.attempt_idle_s;
  core::EvictFirst(envs_, [idle_before](const auto& a, const auto& b) {
    const bool a_over = a.second.finished || a.second.last_frame_s < idle_before;
    const bool b_over = b.second.finished || b.second.last_frame_s < idle_before;
    if (a_over != b_over) return a_over;
    const bool a_newcomer = a.second.frames <= 1;
    const bool b_newcomer = b.second.frames <= 1;
    if (a_newcomer != b_newcomer) return a_newcomer;
    return a.second.last_used < b.second.last_used;
  });
}

PerceptionService::EnvState* PerceptionService::InStepOrder(const msg::SensorRow& row,
                                                            transport::WriterId writer) {
  const AttemptKey key{row.owner(), row.env_id(), row.episode_id(), row.attempt()};
  auto it = envs_.find(key);
  if (it == envs_.end()) {
    // A new attempt (or one that came in mid-episode, to a perception started since): its own
    // extractor, made fresh for its first frame.
    if (envs_.size() >= kMaxExtractors) Evict();
    EnvState state;
    state.rows = StepOrder(row.step());
    it = envs_.emplace(key, std::move(state)).first;
  }
  EnvState& env = it->second;
  if (!env.rows.FromItsWriter(writer)) {  // its frames come from its simulator's writer only
    ++foreign_;
    return nullptr;
  }
  if (env.finished) {  // a row after its attempt's terminal one: a repeat
    ++out_of_order_;
    return nullptr;
  }
  if (!env.rows.IsNext(row.step())) {
    ++out_of_order_;
    return nullptr;
  }
  env.rows.Take(row.step(), writer);
  env.last_used = ++tick_;
  env.last_frame_s = core::MonotonicSeconds();
  ++env.frames;
  return &env;
}

void PerceptionService::FinishWithoutFrame(const msg::SensorRow& row,
                                           transport::WriterId writer) {
  const auto it = envs_.find({row.owner(), row.env_id(), row.episode_id(), row.attempt()});
  if (it == envs_.end()) return;
  EnvState& env = it->second;
  // Only the attempt's own simulator, at its next step: nobody else can end a live attempt.
  if (env.finished || !env.rows.FromItsWriter(writer) || !env.rows.IsNext(row.step())) return;
  env.rows.Take(row.step(), writer);
  env.Finish();
}

msg::ObservationRow PerceptionService::RowHeader(const msg::SensorRow& row) {
  msg::ObservationRow out;
  out.env_id(row.env_id());
  out.episode_id(row.episode_id());
  out.attempt(row.attempt());
  out.step(row.step());
  out.behaviour(row.behaviour());
  out.owner(row.owner());
  out.terminal(row.terminal());
  out.result(row.result());
  return out;
}

std::optional<msg::ObservationRow> PerceptionService::Process(const msg::SensorRow& row,
                                                              transport::WriterId writer) {
  msg::ObservationRow out = RowHeader(row);
  if (!row.has_frame()) {  // an episode that ended in an error: passed on as it is
    if (row.terminal()) FinishWithoutFrame(row, writer);
    return out;
  }
  EnvState* env = InStepOrder(row, writer);
  if (env == nullptr) return std::nullopt;
  std::string error;
  try {
    if (!Extract(row, *env, out, error)) Refuse(row, error, out);
  } catch (const std::exception& e) {
    Refuse(row, e.what(), out);
  }
  if (out.terminal()) env->Finish();
  return out;
}

void PerceptionService::OnBatches(std::vector<msg::SensorBatch>&& batches,
                                  const std::vector<transport::WriterId>& writers) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<RowJob> jobs;
  for (size_t i = 0; i < batches.size(); ++i) {
    const msg::SensorBatch& batch = batches[i];
    ++batches_;
    if (batch.rows().size() > kMaxRowsPerBatch) {
      ++refused_batches_;
      continue;
    }
    for (const auto& row : batch.rows()) {
      RowJob& job = jobs.emplace_back();
      job.batch = &batch;
      job.row = &row;
      job.writer = writers[i];
    }
  }
  if (CanExtractAtOnce(jobs)) {
    ExtractAtOnce(jobs);
  } else {
    for (RowJob& job : jobs) {
      auto processed = Process(*job.row, job.writer);
      job.taken = processed.has_value();
      if (job.taken) job.out = std::move(*processed);
    }
  }
  // One answer per simulator and actor for everything taken at once: batches of one simulator
  // that arrived together go back as one, which keeps its slots in lock-step.
  std::map<std::pair<std::string, std::string>, msg::ObservationBatch> out;
  for (RowJob& job : jobs) {
    if (!job.taken) continue;
    msg::ObservationBatch& answer = out[{job.batch->simulator_id(), job.row->actor()}];
    if (answer.rows().empty()) {
      answer.simulator_id(job.batch->simulator_id());
      answer.actor(job.row->actor());
    }
    answer.frame_publish_ns(job.batch->publish_ns());
    answer.rows().push_back(std::move(job.out));
  }
  const double now = core::MonotonicSeconds();
  for (const auto& [route, answer] : out) {
    if (!observations_.Write(route.second, answer)) ++refused_routes_;
    if (route.second == topics::kLearnerActor) watch_.Add(answer, now);
  }
}

bool PerceptionService::CanExtractAtOnce(const std::vector<RowJob>& jobs) const {
  if (extracting_.Threads() == 1 || jobs.size() < 2) return false;
  // Each row may add an attempt: with no room for all of them, a later row's eviction could take
  // the state of an earlier one, so such takes go row by row.
  if (envs_.size() + jobs.size() > kMaxExtractors) return false;
  // Two rows of one attempt (a repeat, or two steps taken at once) share an extractor.
  std::set<AttemptKey> attempts;
  for (const RowJob& job : jobs) {
    const msg::SensorRow& r = *job.row;
    if (!attempts.insert({r.owner(), r.env_id(), r.episode_id(), r.attempt()}).second) return false;
  }
  return true;
}

void PerceptionService::ExtractAtOnce(std::vector<RowJob>& jobs) {
  // In order, as row by row: the step order and the attempts' states; then the frames of
  // different attempts, each with its own extractor, on the extracting threads at once.
  for (RowJob& job : jobs) {
    const msg::SensorRow& row = *job.row;
    job.out = RowHeader(row);
    if (!row.has_frame()) {
      if (row.terminal()) FinishWithoutFrame(row, job.writer);
      job.taken = true;
      continue;
    }
    job.env = InStepOrder(row, job.writer);
    job.taken = job.env != nullptr;
  }
  extracting_.Run(jobs.size(), [this, &jobs](size_t k) {
    RowJob& job = jobs[k];
    if (job.env == nullptr) return;
    std::string error;
    try {
      if (!Extract(*job.row, *job.env, job.out, error)) Refuse(*job.row, error, job.out);
    } catch (const std::exception& e) {
      Refuse(*job.row, e.what(), job.out);
    }
  });
  for (RowJob& job : jobs) {
    if (job.env != nullptr && job.out.terminal()) job.env->Finish();
  }
}

void PerceptionService::Run() {
  core::Logger("perception")->info("{} ready", id_);
  while (!StopRequested()) {
    // The watcher's rows also go when no frame follows them; the clock ticks at half the period
    // while rows flow, and slowly when none came for a while (an idle perception stays idle).
    const double now = core::MonotonicSeconds();
    const bool flowing = now - watch_.LastAddS() < kWatchIdleAfterS;
    std::this_thread::sleep_for(std::chrono::duration<double>(
        flowing ? watch_.PeriodS() / 2.0 : kWatchIdleTickS));
    watch_.FlushIfDue(core::MonotonicSeconds());
  }
  // The rows gathered for the coordinator go before the participant does: a runner that heard the
  // participant leave before these rows came would re-run their attempts only once they reached
  // it from a new perception, or when their lease ran out.
  watch_.Flush();
  watch_writer_.WaitForAcknowledgments(kWatchLastRowsWaitS);
  status_.PublishNow("stopping");
}

}  // namespace pursuit::services
