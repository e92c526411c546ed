#include "pursuit/robots/head/summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace pursuit::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

HeadMetrics Episode(bool success, double bias, double lag) {
  HeadMetrics m;
  m.success = success;
  m.position_bias_px = bias;
  m.lag_s = lag;
  m.settle_s = kNaN;
  m.overshoot_px = kNaN;
  return m;
}

TEST(Summary, MeanAndStdOverRepeats) {
  const std::vector<std::vector<HeadMetrics>> runs = {
      {Episode(true, 1.0, 0.1), Episode(true, 2.0, kNaN), Episode(false, 3.0, 0.3),
       Episode(false, 4.0, kNaN)},
      {Episode(true, 5.0, kNaN), Episode(true, 6.0, kNaN), Episode(true, 7.0, 0.2),
       Episode(false, 8.0, kNaN)}};
  const ScenarioSummary s = SummariseHead(runs);
  EXPECT_EQ(s.episodes, 4);
  EXPECT_EQ(s.repeats, 2);
  EXPECT_DOUBLE_EQ(s.success_mean, 0.625);
  EXPECT_DOUBLE_EQ(s.success_std, 0.125);
  ASSERT_EQ(s.metrics.size(), 7U);
  const char* names[] = {"position_bias_px", "position_std_px", "velocity_bias_pxps",
                         "velocity_std_pxps", "lag_s", "settle_s", "overshoot_px"};
  for (size_t i = 0; i < 7; ++i) EXPECT_EQ(s.metrics[i].first, names[i]);
  EXPECT_DOUBLE_EQ(s.metrics[0].second, 4.5);
  EXPECT_DOUBLE_EQ(s.metrics[4].second, 0.2);  // NaN episodes skipped
  EXPECT_TRUE(std::isnan(s.metrics[5].second));
}

TEST(Summary, OneRepeatHasZeroStd) {
  const ScenarioSummary s = SummariseHead({{Episode(true, 0, 0), Episode(false, 0, 0)}});
  EXPECT_EQ(s.repeats, 1);
  EXPECT_DOUBLE_EQ(s.success_mean, 0.5);
  EXPECT_DOUBLE_EQ(s.success_std, 0.0);
}

TEST(Summary, EmptyIsZeroAndNull) {
  const ScenarioSummary s = SummariseHead({});
  EXPECT_EQ(s.episodes, 0);
  EXPECT_EQ(s.repeats, 0);
  const nlohmann::json j = ToJson(s);
  EXPECT_EQ(j["success_mean"], 0.0);
  EXPECT_TRUE(j["lag_s"].is_null());
}

TEST(Summary, JsonFieldsAndNullForNaN) {
  const ScenarioSummary s =
      SummariseHead({{Episode(true, 1.5, 0.25)}, {Episode(false, 2.5, kNaN)}});
  const nlohmann::json j = ToJson(s);
  EXPECT_DOUBLE_EQ(j.at("success_mean").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j.at("success_std").get<double>(), 0.5);
  EXPECT_EQ(j.at("episodes").get<int>(), 1);
  EXPECT_EQ(j.at("repeats").get<int>(), 2);
  EXPECT_DOUBLE_EQ(j.at("position_bias_px").get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j.at("lag_s").get<double>(), 0.25);
  EXPECT_TRUE(j.at("settle_s").is_null());
  EXPECT_TRUE(j.at("overshoot_px").is_null());
  // Serialises to valid JSON (NaN would not).
  nlohmann::json parsed;
  EXPECT_NO_THROW(parsed = nlohmann::json::parse(j.dump()));
  EXPECT_EQ(parsed, j);
  EXPECT_EQ(j.size(), 11U);
}

}  // namespace
}  // namespace pursuit::eval
