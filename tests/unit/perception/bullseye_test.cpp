#include "pursuit/perception/bullseye.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace pursuit::perception {
namespace {

TEST(Bullseye, PatternAndSize) {
  const cv::Mat t = MakeBullseyeTemplate(32);
  ASSERT_EQ(t.type(), CV_8UC1);
  ASSERT_EQ(t.rows, 32);
  ASSERT_EQ(t.cols, 32);
  // Corners are background, the centre dark, the ring (r ~ 0.4R = 6.4 px) bright, and the outer
  // disc (r ~ 0.8R = 12.8 px) dark.
  EXPECT_EQ(t.at<uint8_t>(0, 0), 128);
  EXPECT_EQ(t.at<uint8_t>(31, 31), 128);
  EXPECT_EQ(t.at<uint8_t>(16, 16), 30);
  EXPECT_EQ(t.at<uint8_t>(16, 16 + 6), 225);
  EXPECT_EQ(t.at<uint8_t>(16, 16 + 12), 30);
  EXPECT_EQ(t.at<uint8_t>(16 - 12, 16), 30);
}

TEST(Bullseye, SymmetricAndAntiAliased) {
  const cv::Mat t = MakeBullseyeTemplate(16);
  bool has_intermediate = false;
  for (int i = 0; i < 16; ++i) {
    for (int j = 0; j < 16; ++j) {
      EXPECT_EQ(t.at<uint8_t>(i, j), t.at<uint8_t>(15 - i, j));
      EXPECT_EQ(t.at<uint8_t>(i, j), t.at<uint8_t>(j, i));
      const int v = t.at<uint8_t>(i, j);
      if (v != 30 && v != 128 && v != 225) has_intermediate = true;
    }
  }
  EXPECT_TRUE(has_intermediate);
}

TEST(Bullseye, RejectsTinySize) { EXPECT_THROW(MakeBullseyeTemplate(2), std::invalid_argument); }

}  // namespace
}  // namespace pursuit::perception
