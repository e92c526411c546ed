// System test (seed 000 §V-A): WFNN Q-learning, trained on static targets through the full
// five-service pipeline with a fixed seed, learns to fixate them: its RMS pixel error on the
// static scenario reaches a threshold that the same network untrained does not reach.
#include <gtest/gtest.h>

#include <cmath>

#include "../integration/test_support.hpp"

namespace pursuit::testing {
namespace {

const std::string kExperiment = SourceDir() + "/deploy/experiments/head-static-wfnn.yaml";
// Lock-step without the actuation delay: the plain fixation task of §V-A.
const std::string kOverrides =
    " --set scenarios.head/static.action_delay_steps=0 --set scenarios.head/swing.action_delay_steps=0";

double RmsError(const nlohmann::json& m) {
  return std::hypot(m["position_bias_px"].get<double>(), m["position_std_px"].get<double>());
}

TEST(WfnnFixation, TrainedControllerFixatesWhereTheUntrainedOneDoesNot) {
  const std::string out = FreshDir("wfnn-fixation");
  const auto train = RunCommand(Bin("pursuit") + " train " + kExperiment + " --out " + out +
                                " --domain 171 --log-level warn" + kOverrides +
                                " --set train.episodes=80 --set eval.policies=[wfnn]"
                                " --set eval.scenarios=[head/static]");
  ASSERT_EQ(train.exit_code, 0) << train.output;
  const auto report = ReadJson(out + "/report.json");
  EXPECT_EQ(report["env_steps"], 80 * 90);
  EXPECT_EQ(report["checkpoint"]["replay_updates"], 300 * 80 * 90);  // the experiment's ratio
  const auto& trained = report["eval"]["head/static"];

  const auto untrained_run =
      RunCommand(Bin("pursuit") + " eval --policy wfnn --scenario head/static --episodes 6 --json" +
                 " --log-level warn --domain 172 --experiment " + kExperiment + kOverrides +
                 " --seed " + std::to_string(report["eval"]["head/static"]["seed"].get<uint64_t>()) +
                 " --out " + out + "/untrained.json");
  ASSERT_EQ(untrained_run.exit_code, 0) << untrained_run.output;
  const auto untrained =
      nlohmann::json::parse(untrained_run.output.substr(untrained_run.output.find('{')));

  const double trained_rms = RmsError(trained);
  const double untrained_rms = RmsError(untrained);
  std::printf("static fixation RMS error: trained %.1f px (success %.2f), untrained %.1f px "
              "(success %.2f)\n",
              trained_rms, trained["success_mean"].get<double>(), untrained_rms,
              untrained["success_mean"].get<double>());
  EXPECT_LT(trained_rms, 25.0);
  EXPECT_GT(untrained_rms, 30.0);
  EXPECT_GT(trained["success_mean"].get<double>(), untrained["success_mean"].get<double>());
}

}  // namespace
}  // namespace pursuit::testing
