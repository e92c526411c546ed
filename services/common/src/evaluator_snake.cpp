// The evaluator's snake evaluations (seed 002 §5.4): success rates over repeats, the mean episode
// length, and the first episode's trace with its sensor images for the trajectory plot and video.
#include <opencv2/core.hpp>

#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/core/seeding.hpp"
#include "pursuit/eval/snake_metrics.hpp"
#include "pursuit/learn/policy_registry.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/evaluator_service.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/snake_trace.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

msg::EvalReport EvaluatorService::HandleSnake(const msg::EvalRequest& request) {
  auto log = core::Logger("evaluator");
  const ScenarioShape shape =
      ShapeOfScenario(request.scenario(), request.scenario_yaml(), "scenario overrides");
  {
    std::lock_guard<std::mutex> lock(policy_mutex_);
    policy_ = learn::LoadPolicy(request.policy(), shape.options, shape.observation_size,
                                shape.action_size);
    policy_name_ = request.policy();
  }
  log->info("evaluating {} on {}: {} episodes x {} repeats", request.policy(), request.scenario(),
            request.episodes(), request.repeats());
  std::vector<coord::EpisodeSpec> specs;
  std::map<uint64_t, uint32_t> repeat_of;
  for (uint32_t r = 0; r < request.repeats(); ++r) {
    for (uint32_t e = 0; e < request.episodes(); ++e) {
      const uint64_t id = next_episode_id_++;
      specs.push_back({id, core::EpisodeSeed(request.seed(), r * request.episodes() + e),
                       request.scenario(), request.scenario_yaml(), request.policy()});
      repeat_of[id] = r;
    }
  }
  // The first episode's sensor images, for the video: a reader that lives for this request only
  // (frames of every other episode are dropped at once).
  const uint64_t recorded = specs.front().episode_id;
  std::mutex images_mutex;
  std::map<uint32_t, cv::Mat> images;
  transport::Reader<msg::SensorFramePubSubType> frames(
      participant_, topics::kSensorFrame, transport::Purpose::kControl,
      [&](msg::SensorFrame&& f) {
        if (f.episode_id() != recorded || f.actor() != id_) return;
        std::string error;
        const auto image = FrameImage(f, error);
        if (!image) return;
        std::lock_guard<std::mutex> lock(images_mutex);
        images[f.step()] = image->clone();
      });
  const size_t simulators = peers_.Live("simulator").size();
  for (int i = 0; i < 100 && static_cast<size_t>(frames.MatchedWriters()) < simulators; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  std::vector<std::vector<eval::SnakeEpisodeResult>> per_repeat(request.repeats());
  nlohmann::json first_trace;
  uint64_t failed = 0;
  runner_.Run(
      specs,
      [&](coord::CompletedEpisode&& ep) {
        ++episodes_;
        const uint32_t r = repeat_of.at(ep.key.episode_id);
        if (ep.failed) {
          ++failed;
          per_repeat[r].push_back(eval::SnakeEpisodeResult{});  // counts as unsuccessful
          return;
        }
        per_repeat[r].push_back(SnakeResultOf(ep));
        if (ep.key.episode_id == recorded) {
          std::lock_guard<std::mutex> lock(images_mutex);
          first_trace = SnakeTraceToJson(ep, images);
        }
      },
      StopFlag(), ActingHooks());
  return Answer(eval::ToJson(eval::SummariseSnake(per_repeat)), request, failed,
                std::move(first_trace));
}

}  // namespace pursuit::services
