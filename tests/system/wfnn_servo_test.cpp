// System test (seed 001 §5, issue 13): WFNN with advantage learning, fed its own reading of the
// reward (the servo view), learns to servo through the full pipeline with a fixed seed: after
// the experiment's training its frozen checkpoint brings more targets, placed anywhere in view,
// to the goal position within the 12 s episode than the same learner untrained (the same seed's
// initial weights, no replay update), and sooner on average, failures counted as the episode's
// 12 s. The trained servo is the experiment's best checkpoint on held-out episodes
// (eval.keep_best, a point every 4 episodes; Adam, the Huber loss, double Q-learning). sync_replay
// makes the run repeat exactly. Seed 1 gave 1.0 success (2.04 s to goal; 1.63 s with the file's
// settings before 2026-12-25) against 0.2 (1.55 s, targets that began near the goal) untrained:
// docs/results/mobile.md.
#include <gtest/gtest.h>

#include "../integration/test_support.hpp"

namespace pursuit::testing {
namespace {

nlohmann::json ServoRun(const std::string& name, const std::string& sets) {
  const std::string out = FreshDir(name);
  const auto r = RunCommand(Bin("pursuit") + " train " + SourceDir() +
                            "/deploy/experiments/mobile-servo.yaml --out " + out +
                            " --domain 168 --set eval.policies=[wfnn] " + sets);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return ReadJson(out + "/report.json");
}

// Mean time to the goal over the episodes, an episode that never got there counted as 12 s.
double MeanTimeToGoal(const nlohmann::json& servo) {
  const double success = servo["success_mean"].get<double>();
  const double reached = success > 0 ? servo["time_to_goal_s"].get<double>() : 0.0;
  return success * reached + (1.0 - success) * 12.0;
}

TEST(WfnnServo, TheTrainedServoReachesTheGoalSoonerAndMoreOftenThanUntrained) {
  const auto trained = ServoRun("wfnn-servo", "");
  const auto untrained =
      ServoRun("wfnn-servo-untrained", "--set train.episodes=4 --set learner.replay_ratio=0 "
                                       "--set eval.every=0 --set eval.keep_best=false");
  ASSERT_TRUE(trained["best_checkpoint"].is_object()) << trained.dump(1);
  ASSERT_EQ(untrained["checkpoint"]["replay_updates"], 0) << untrained.dump(1);
  ASSERT_GT(trained["checkpoint"]["replay_updates"].get<double>(), 100000) << trained.dump(1);
  const auto& a = trained["eval_by_policy"]["wfnn"]["mobile/servo"];
  const auto& b = untrained["eval_by_policy"]["wfnn"]["mobile/servo"];
  std::printf("success %.2f trained, %.2f untrained; mean time to goal %.2f s against %.2f s\n",
              a["success_mean"].get<double>(), b["success_mean"].get<double>(),
              MeanTimeToGoal(a), MeanTimeToGoal(b));
  EXPECT_GE(a["success_mean"].get<double>(), b["success_mean"].get<double>() + 0.3);
  EXPECT_LT(MeanTimeToGoal(a), MeanTimeToGoal(b) - 2.0);
}

}  // namespace
}  // namespace pursuit::testing
