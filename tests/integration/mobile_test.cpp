// The mobile robot (seed 001) through the real services over DDS: the hard-wired servo reaches
// its targets, the traced episode's path is plotted and its camera view filmed; both behaviours
// of a WFNN team learn side by side from the pooled experience, with and without sharing; bad
// mobile scenarios are refused before any episode, naming the file, line and key; eval.keep_best
// evaluates the best checkpoint of held-out episodes. Domains 226, 227, 166, 167 and 187.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.hpp"

namespace pursuit::testing {
namespace {

TEST(Mobile, TheHardwiredServoReachesItsTargetsThroughTheServices) {
  const std::string dir = FreshDir("mobile-eval");
  std::filesystem::create_directories(dir);
  const auto r = RunCommand(Bin("pursuit") + " eval --policy hardwired-servo --scenario "
                            "mobile/servo --episodes 8 --domain 226 --out " + dir + "/servo.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto result = ReadJson(dir + "/servo.json");
  EXPECT_GE(result["success_mean"].get<double>(), 0.75) << result.dump(1);
  EXPECT_GT(result["time_to_goal_s"].get<double>(), 0.0) << result.dump(1);
  EXPECT_EQ(result["collisions_per_min"].get<double>(), 0.0) << result.dump(1);
  EXPECT_TRUE(std::filesystem::exists(dir + "/servo.path.png")) << r.output;
  // The first episode's camera view with the carpet grid and the tracked target (Fig. 1).
  ASSERT_TRUE(std::filesystem::exists(dir + "/servo.camera.avi")) << r.output;
  EXPECT_GT(std::filesystem::file_size(dir + "/servo.camera.avi"), 10000U);
}

// A short forage run of deploy/experiments/mobile-forage.yaml: 4 episodes of 10 s, evaluated on
// 1 servo episode after the 4th.
nlohmann::json ForageReport(const std::string& name, const std::string& domain,
                            const std::string& sets) {
  const std::string dir = FreshDir(name);
  const auto r = RunCommand(
      Bin("pursuit") + " train " + SourceDir() + "/deploy/experiments/mobile-forage.yaml --out " +
      dir + " --domain " + domain + " --set train.episodes=4 --set eval.episodes=1 --set " +
      "eval.scenarios=[mobile/servo] --set eval.policies=[wfnn-team] --set " +
      "scenarios.mobile/forage.episode_s=10 " + sets);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return ReadJson(dir + "/report.json");
}

double CounterAtEnd(const nlohmann::json& report, const std::string& name) {
  const auto& points = report.at("eval_curve").at("points");
  if (points.empty() || !points.back().contains("learner_counters")) return -1.0;
  return points.back()["learner_counters"].value(name, -1.0);
}

TEST(Mobile, AWatchingServoLearnsFromTheWanderingStepsInWhichATargetWasTracked) {
  // Seed 001 §6: "data gathered while wandering is provided to the learning to servo system".
  const auto report = ForageReport("forage-share", "166", "--set learner.team.training_actor=wander");
  const double steps = report.at("env_steps").get<double>();
  EXPECT_EQ(steps, 4 * 100.0);
  EXPECT_EQ(CounterAtEnd(report, "wander_acted"), steps) << report.dump(1);
  EXPECT_EQ(CounterAtEnd(report, "servo_acted"), 0.0);
  EXPECT_EQ(CounterAtEnd(report, "wander_replay_size"), steps);
  // The servo took the steps that began with a target tracked, and only those.
  const double viewed = CounterAtEnd(report, "servo_viewed");
  EXPECT_GT(viewed, 0.0) << report.dump(1);
  EXPECT_EQ(viewed + CounterAtEnd(report, "servo_not_viewed"), steps);
  EXPECT_EQ(CounterAtEnd(report, "servo_replay_size"), viewed);
  // The evaluator loaded the team's checkpoint and ran it on the curve's scenario.
  EXPECT_EQ(report["eval_curve"]["scenario"], "mobile/servo");
  EXPECT_TRUE(report["eval_curve"]["points"].back().contains("result")) << report.dump(1);
  EXPECT_EQ(report["eval"]["mobile/servo"]["episodes"], 1) << report.dump(1);
}

TEST(Mobile, WithoutSharingEachBehaviourLearnsOnlyFromTheStepsItActed) {
  const auto report =
      ForageReport("forage-alone", "167", "--set learner.team.share_experience=false");
  const double steps = report.at("env_steps").get<double>();
  const double servo = CounterAtEnd(report, "servo_acted");
  const double wander = CounterAtEnd(report, "wander_acted");
  EXPECT_GT(servo, 0.0) << report.dump(1);  // servoing dominated while a target was tracked
  EXPECT_GT(wander, 0.0);
  EXPECT_EQ(servo + wander, steps);
  EXPECT_EQ(CounterAtEnd(report, "servo_replay_size"), servo);
  EXPECT_EQ(CounterAtEnd(report, "wander_replay_size"), wander);
}

// `pursuit train` of an experiment whose mobile/servo scenario has `scenario_yaml` (indented
// under it); returns the experiment's path in `path`.
std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// 12 servo episodes, evaluated on 4 held-out episodes after every 4th: the final evaluation runs
// the point with the highest success rate (the later one of a tie), copied to best.learner. The
// test checks which checkpoint is evaluated, not how well it learned, so the learner makes one
// update per transition instead of the experiment's 100 (under the sanitizers 100 took > 300 s).
TEST(Mobile, KeepBestRunsTheFinalEvaluationOnTheBestCheckpointOfHeldOutEpisodes) {
  const std::string dir = FreshDir("mobile-keep-best");
  const auto r = RunCommand(
      Bin("pursuit") + " train " + SourceDir() + "/deploy/experiments/mobile-servo.yaml --out " +
      dir + " --domain 187 --set train.episodes=12 --set eval.every=4 --set eval.episodes=4 " +
      "--set eval.policies=[wfnn] --set eval.keep_best=true --set learner.replay_ratio=1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto report = ReadJson(dir + "/report.json");
  const auto& points = report["eval_curve"]["points"];
  ASSERT_EQ(points.size(), 3U) << points.dump(1);
  std::size_t best = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i]["result"]["success_mean"] >= points[best]["result"]["success_mean"]) best = i;
  }
  const auto& chosen = report["best_checkpoint"];
  ASSERT_TRUE(chosen.is_object()) << report.dump(1);
  EXPECT_EQ(chosen["episodes"], points[best]["episodes"]);
  EXPECT_EQ(chosen["score"], points[best]["result"]["success_mean"]);
  EXPECT_EQ(chosen["path"], dir + "/best.learner");
  // best.learner is that point's checkpoint, byte for byte (the store still has all three).
  const std::string evaluated = points[best]["result"]["policy"];
  ASSERT_TRUE(std::filesystem::exists(evaluated)) << evaluated;
  EXPECT_EQ(Bytes(dir + "/best.learner"), Bytes(evaluated));
  // The points ran held-out episodes: not the final evaluation's.
  EXPECT_NE(points[0]["result"]["seed"], report["eval"]["mobile/servo"]["seed"]);
}

CommandResult TrainServoWith(const std::string& name, const std::string& scenario_yaml,
                             std::string& path) {
  path = WriteFile(FreshDir(name) + "/bad.yaml",
                   "name: x\n"
                   "train: {scenario: mobile/servo, behaviour: wfnn}\n"
                   "scenarios:\n"
                   "  mobile/servo:\n" + scenario_yaml);
  return RunCommand(Bin("pursuit") + " train " + path + " --out " + FreshDir(name + "-run") +
                    " --domain 227");
}

TEST(Mobile, BadMobileScenariosAreRefusedNamingFileLineAndKey) {
  std::string path;
  const auto r = TrainServoWith("mobile-keys",
                                "    layout: {pilars: 3}\n"
                                "    camera: {pitch_deg: 120}\n",
                                path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(path + ":5: scenarios.mobile/servo.layout.pilars"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("scenarios.mobile/servo.camera.pitch_deg"), std::string::npos)
      << r.output;
  const auto t = TrainServoWith("mobile-target", "    target_px: [300, 20]\n", path);
  EXPECT_NE(t.exit_code, 0) << t.output;
  EXPECT_NE(t.output.find("target_px: (300, 20) is outside the 112 x 80 image"),
            std::string::npos)
      << t.output;
}

}  // namespace
}  // namespace pursuit::testing
