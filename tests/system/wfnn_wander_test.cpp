// System test (seed 001 §4): WFNN with advantage learning learns to wander through the full
// pipeline with a fixed seed: after 16 minutes of wandering its frozen checkpoint earns more of
// Table 1's reward (visible carpet, forward speed, smoothness) than after its first 4 minutes and
// than the hard-wired wander, and the infra-red vetoes that kept it safe were logged.
// Seeds 1 and 2 gave final returns of 217 and 327 per 60 s episode, against 46 and -113 after 4
// episodes and 5 and -13 for the hard-wired wander (docs/results/mobile.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "../integration/test_support.hpp"

namespace pursuit::testing {
namespace {

TEST(WfnnWander, LearnedWanderingEarnsMoreThanItsStartAndTheHardwiredWander) {
  const std::string out = FreshDir("wfnn-wander");
  const auto train = RunCommand(Bin("pursuit") + " train " + SourceDir() +
                                "/deploy/experiments/mobile-wander.yaml --out " + out +
                                " --domain 228 --log-level info");
  ASSERT_EQ(train.exit_code, 0) << train.output;
  const auto report = ReadJson(out + "/report.json");
  const auto& points = report["eval_curve"]["points"];
  ASSERT_EQ(points.size(), 4U) << report.dump(1);
  const double first = points.front()["result"]["mean_return"].get<double>();
  const double learned = report["eval_by_policy"]["wfnn"]["mobile/wander"]["mean_return"];
  const double hardwired =
      report["eval_by_policy"]["hardwired-wander"]["mobile/wander"]["mean_return"];
  std::printf("mean return per episode: after 4 episodes %.1f, after 16 %.1f, hard-wired %.1f\n",
              first, learned, hardwired);
  EXPECT_GT(learned, first);
  EXPECT_GT(learned, hardwired + 100.0);
  const std::string logs =
      ReadText(out + "/logs/simulator-0.log") + ReadText(out + "/logs/simulator-1.log");
  EXPECT_NE(logs.find("infra-red veto"), std::string::npos);

  // The training episodes' own figures (episodes.csv, report.json's training_figures): 16 rows,
  // 8 bins of 2 episodes in id order, whose returns average to metrics.csv's batches of 4.
  const std::string csv = ReadText(out + "/episodes.csv");
  EXPECT_EQ(csv.rfind("episode,steps,return,minutes,distance_per_min,vetoes_per_min,", 0), 0u)
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 17) << csv;
  const auto& bins = report["training_figures"]["bins"];
  ASSERT_EQ(bins.size(), 8u) << report["training_figures"].dump(1);
  double vetoes = 0.0;
  for (const auto& b : bins) {
    EXPECT_EQ(b["episodes"], 2);
    EXPECT_GT(b["distance_per_min"].get<double>(), 0.0);
    vetoes += b["vetoes_per_min"].get<double>();
  }
  EXPECT_GT(vetoes, 0.0);
  const std::string metrics = ReadText(out + "/metrics.csv");
  const size_t row = metrics.find('\n') + 1;  // the first batch: episodes 0-3
  std::vector<double> cells;
  std::stringstream first_row(metrics.substr(row, metrics.find('\n', row) - row));
  for (std::string cell; std::getline(first_row, cell, ',');) cells.push_back(std::stod(cell));
  ASSERT_GE(cells.size(), 4u) << metrics;
  EXPECT_NEAR((bins[0]["mean_return"].get<double>() + bins[1]["mean_return"].get<double>()) / 2,
              cells[3], 1e-3 * (1.0 + std::abs(cells[3])));
}

}  // namespace
}  // namespace pursuit::testing
