// Base64 against RFC 4648's test vectors, and a round trip of every byte value.
#include "pursuit/core/base64.hpp"

#include <gtest/gtest.h>

namespace pursuit::core {
namespace {

std::vector<uint8_t> Bytes(const std::string& s) { return {s.begin(), s.end()}; }

TEST(Base64, MatchesTheRfcVectors) {
  EXPECT_EQ(Base64Encode(Bytes("")), "");
  EXPECT_EQ(Base64Encode(Bytes("f")), "Zg==");
  EXPECT_EQ(Base64Encode(Bytes("fo")), "Zm8=");
  EXPECT_EQ(Base64Encode(Bytes("foo")), "Zm9v");
  EXPECT_EQ(Base64Encode(Bytes("foobar")), "Zm9vYmFy");
  EXPECT_EQ(Base64Decode("Zm9vYg=="), Bytes("foob"));
  EXPECT_EQ(Base64Decode("Zm9v\nYmE="), Bytes("fooba"));  // a line break is skipped
}

TEST(Base64, EveryByteValueSurvivesARoundTrip) {
  std::vector<uint8_t> all;
  for (int i = 0; i < 256; ++i) all.push_back(static_cast<uint8_t>(i));
  EXPECT_EQ(Base64Decode(Base64Encode(all)), all);
}

}  // namespace
}  // namespace pursuit::core
