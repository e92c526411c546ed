#include "pursuit/coord/run_directory.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "pursuit/core/errors.hpp"

namespace pursuit::coord {
namespace {

TEST(RunDirectory, WritesConfigMetricsAndReport) {
  const auto dir = std::filesystem::temp_directory_path() / "pursuit_run_dir_test";
  std::filesystem::remove_all(dir);
  {
    RunDirectory run(dir.string());
    run.WriteConfig("seed: 1\n");
    run.AppendMetrics({"iteration", "mean_reward"}, {0, -1.5});
    run.AppendMetrics({"iteration", "mean_reward"}, {1, -1.0});
    run.WriteReport({{"experiment", "x"}});
  }
  std::ifstream csv(dir / "metrics.csv");
  std::stringstream ss;
  ss << csv.rdbuf();
  EXPECT_EQ(ss.str(), "iteration,mean_reward\n0,-1.5\n1,-1\n");
  EXPECT_TRUE(std::filesystem::exists(dir / "report.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "config.yaml"));
  // An existing, non-empty run directory is never reused.
  EXPECT_THROW(RunDirectory{dir.string()}, core::UsageError);
  std::filesystem::remove_all(dir);
}

TEST(RunDirectory, DefaultPathNamesTheExperiment) {
  EXPECT_EQ(DefaultRunPath("head-tpm").rfind("runs/head-tpm-", 0), 0U);
}

}  // namespace
}  // namespace pursuit::coord
