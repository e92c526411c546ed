#include "pursuit/core/config_node.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pursuit/core/errors.hpp"

namespace pursuit::core {
namespace {

TEST(ConfigNode, ReadsTypedValuesWithDefaults) {
  auto root = ConfigNode::LoadString("a: 1.5\nb: {c: 3, d: [1, 2]}\nname: x\n", "test.yaml");
  EXPECT_DOUBLE_EQ(root.GetDouble("a", 0.0), 1.5);
  EXPECT_DOUBLE_EQ(root.GetDouble("missing", 7.0), 7.0);
  EXPECT_EQ(root.Child("b").GetInt("c", 0, 0, 10), 3);
  EXPECT_EQ(root.Child("b").GetDoubleList("d", {}), (std::vector<double>{1, 2}));
  EXPECT_EQ(root.GetString("name", ""), "x");
  EXPECT_TRUE(root.Problems().Empty());
}

TEST(ConfigNode, ReportsEveryProblemWithFileLineAndKey) {
  auto root = ConfigNode::LoadString("a: abc\nb:\n  c: 99\nkind: nope\n", "exp.yaml");
  root.GetDouble("a", 0.0);
  root.Child("b").GetInt("c", 0, 0, 10);
  root.GetChoice("kind", "x", {"x", "y"});
  const auto& all = root.Problems().All();
  ASSERT_EQ(all.size(), 3U);
  EXPECT_NE(all[0].find("exp.yaml:1: a"), std::string::npos) << all[0];
  EXPECT_NE(all[1].find("exp.yaml:3: b.c"), std::string::npos) << all[1];
  EXPECT_NE(all[1].find("[0, 10]"), std::string::npos) << all[1];
  EXPECT_NE(all[2].find("accepted: x, y"), std::string::npos) << all[2];
  EXPECT_THROW(root.Problems().ThrowIfAny(), ConfigError);
}

TEST(ConfigNode, ListsOfMappingsKeepTheirPathAndLine) {
  auto root = ConfigNode::LoadString("segs:\n  - {kind: a}\n  - 3\n  - {kind: b, n: x}\n",
                                     "track.yaml");
  const auto list = root.ChildList("segs");
  ASSERT_EQ(list.size(), 2U);
  EXPECT_EQ(list[0].GetString("kind", ""), "a");
  list[1].GetInt("n", 0, 0, 10);
  const auto& all = root.Problems().All();
  ASSERT_EQ(all.size(), 2U);
  EXPECT_NE(all[0].find("track.yaml:3: segs[1]: expected a mapping"), std::string::npos) << all[0];
  EXPECT_NE(all[1].find("track.yaml:4: segs[2].n"), std::string::npos) << all[1];
  EXPECT_TRUE(root.ChildList("missing").empty());
  auto scalar = ConfigNode::LoadString("segs: 5\n", "t.yaml");
  EXPECT_TRUE(scalar.ChildList("segs").empty());
  EXPECT_EQ(scalar.Problems().All().size(), 1U);
}

TEST(ConfigNode, UnknownKeysAreRejected) {
  auto root = ConfigNode::LoadString("seed: 1\nsede: 2\n", "exp.yaml");
  root.RejectUnknownKeys({"seed"});
  ASSERT_EQ(root.Problems().All().size(), 1U);
  EXPECT_NE(root.Problems().All()[0].find("exp.yaml:2: sede"), std::string::npos);
}

TEST(ConfigNode, MalformedYamlNamesFileAndLine) {
  try {
    ConfigNode::LoadString("a: 1\nb: [1, 2\n", "bad.yaml");
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("malformed YAML"), std::string::npos) << e.what();
  }
}

TEST(ConfigNode, MissingFileIsAUsageError) {
  EXPECT_THROW(ConfigNode::LoadFile("/nonexistent/pursuit.yaml"), UsageError);
}

TEST(ConfigNode, LoadsFileFromDisk) {
  const auto path = std::filesystem::temp_directory_path() / "pursuit_config_test.yaml";
  std::ofstream(path) << "train:\n  episodes: 4\n";
  auto root = ConfigNode::LoadFile(path.string());
  EXPECT_EQ(root.Child("train").GetInt("episodes", 0, 1, 100), 4);
  std::filesystem::remove(path);
}

TEST(ConfigNode, OverridesCreateAndReplaceNestedKeys) {
  auto root = ConfigNode::LoadString("train: {episodes: 4}\n", "exp.yaml");
  root.ApplyOverride("train.episodes=9");
  root.ApplyOverride("scenarios.head/swing.pendulum.length_m=1.2");
  EXPECT_EQ(root.Child("train").GetInt("episodes", 0, 0, 100), 9);
  EXPECT_DOUBLE_EQ(
      root.Child("scenarios").Child("head/swing").Child("pendulum").GetDouble("length_m", 0), 1.2);
  EXPECT_THROW(root.ApplyOverride("novalue"), UsageError);
  EXPECT_THROW(root.ApplyOverride("train.episodes.x=1"), UsageError);
}

}  // namespace
}  // namespace pursuit::core
