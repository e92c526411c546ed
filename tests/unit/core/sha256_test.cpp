#include "pursuit/core/sha256.hpp"

#include <gtest/gtest.h>

#include <string>

namespace pursuit::core {
namespace {

// FIPS 180-2, appendix B (and the empty message).
TEST(Sha256, FipsVectors) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, MillionAInUnevenChunksMatchesOneShot) {
  const std::string message(1000000, 'a');
  Sha256 hash;
  size_t done = 0;
  for (size_t chunk = 1; done < message.size(); chunk = chunk * 3 % 997 + 1) {
    const size_t n = std::min(chunk, message.size() - done);
    hash.Update(std::string_view(message).substr(done, n));
    done += n;
  }
  EXPECT_EQ(Sha256DigestHex(hash.Finish()),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// Lengths around the padding boundaries (55/56 bytes left in the last block); expected values
// from coreutils sha256sum.
TEST(Sha256, PaddingBoundaries) {
  const std::pair<size_t, const char*> cases[] = {
      {55, "d5e285683cd4efc02d021a5c62014694958901005d6f71e89e0989fac77e4072"},
      {56, "04c26261370ee7541549d16dee320c723e3fd14671e66a099afe0a377c16888e"},
      {63, "75220b47218278e656f2013bb8f0c455a25eaf01e86c64924e9d48d89776d6f2"},
      {64, "7ce100971f64e7001e8fe5a51973ecdfe1ced42befe7ee8d5fd6219506b5393c"},
      {65, "9537c5fdf120482f7d58d25e9ed583f52c02b4e304ea814db1633ad565aed7e9"},
      {119, "000b48d4edf0fa7bee3c6236ecd2785baa5db4eeb8bb54341b029e0d9fa5fb0c"},
      {120, "13f05a0b594787f5ecd315edc96141bd3243203d1b7d4f0836f37308b276ba98"},
  };
  for (const auto& [n, hex] : cases) {
    EXPECT_EQ(Sha256Hex(std::string(n, 'x')), hex) << n << " bytes";
    Sha256 bytewise;
    for (size_t i = 0; i < n; ++i) bytewise.Update("x");
    EXPECT_EQ(Sha256DigestHex(bytewise.Finish()), hex) << n << " bytes, one at a time";
  }
}

TEST(Sha256, AllByteValuesAndReuseAfterFinish) {
  std::string all;
  for (int r = 0; r < 4; ++r) {
    for (int b = 0; b < 256; ++b) all.push_back(static_cast<char>(b));
  }
  Sha256 hash;
  hash.Update(all);
  EXPECT_EQ(Sha256DigestHex(hash.Finish()),
            "785b0751fc2c53dc14a4ce3d800e69ef9ce1009eb327ccf458afe09c242c26c9");
  hash.Update("abc");  // Finish reset the state to the empty message
  EXPECT_EQ(Sha256DigestHex(hash.Finish()),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

}  // namespace
}  // namespace pursuit::core
