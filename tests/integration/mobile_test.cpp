// The mobile robot (seed 001) through the real services over DDS: the hard-wired servo reaches
// its targets, the traced episode's path is plotted and its camera view filmed; bad mobile scenarios are refused before
// any episode, naming the file, line and key. Domains 226 and 227.
#include <gtest/gtest.h>

#include <filesystem>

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

// `pursuit train` of an experiment whose mobile/servo scenario has `scenario_yaml` (indented
// under it); returns the experiment's path in `path`.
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
