// learner.wfnn.inputs: a behaviour that sees part of a shared observation picks its values by
// name; the others reach the network as 0, so they cannot move its actions.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pursuit/core/config_node.hpp"
#include "pursuit/learn/learner_configs.hpp"
#include "pursuit/learn/wfnn.hpp"

namespace pursuit::learn {
namespace {

LearnerSpec Spec() {
  return {4, {-1.0}, {1.0}, 0.1, {"grid", "x", "y", "t"}};
}

LearnerConfigs Read(const std::string& yaml) {
  const auto root = core::ConfigNode::LoadString(yaml, "experiment.yaml");
  LearnerConfigs configs;
  ApplyLearnerSections(root, configs, 1);
  root.Problems().ThrowIfAny();
  return configs;
}

TEST(LearnerInputs, NamedInputsAreKeptAndTheRestIgnored) {
  LearnerConfigs configs = Read("learner: {wfnn: {inputs: [x, t]}}");
  EXPECT_EQ(FitLearners(configs, Spec(), "wfnn"), "");
  ASSERT_EQ(configs.wfnn.state_scale.size(), 4U);
  WfnnLearner wfnn(configs.wfnn);
  wfnn.SetExploration(false);
  Matrix a(2, 4), b(2, 4);
  a << 0.3, 0.5, -0.2, 0.1, -5.0, 0.5, 9.0, 0.1;  // same x and t, other grid and y
  b << 0.9, 0.5, 0.7, 0.1, 2.0, 0.5, -3.0, 0.1;
  const Matrix ua = wfnn.Act(a), ub = wfnn.Act(b);
  EXPECT_EQ(ua, ub);
  Matrix c = a;
  c(0, 1) = -0.5;  // another x: another action
  EXPECT_NE(wfnn.Act(c)(0, 0), ua(0, 0));
}

TEST(LearnerInputs, AnUnknownNameIsRefusedWithTheNamesTheScenarioObserves) {
  LearnerConfigs configs = Read("learner: {wfnn: {inputs: [x, z]}}");
  const std::string why = FitLearners(configs, Spec(), "wfnn");
  EXPECT_NE(why.find("learner.wfnn.inputs names z, which the scenario does not observe (it "
                     "observes grid, x, y, t)"),
            std::string::npos)
      << why;
}

TEST(LearnerInputs, InputsAndAStateScaleTogetherAreAProblemOfTheFile) {
  try {
    Read("learner: {wfnn: {inputs: [x], state_scale: [1, 1, 1, 1]}}");
    FAIL() << "accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("set either inputs or state_scale/state_offset"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pursuit::learn
