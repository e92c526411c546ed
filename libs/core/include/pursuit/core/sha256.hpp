#pragma once
// SHA-256 (FIPS 180-4) of byte strings, for checksums of files the project writes itself
// (checkpoints, manifests). Not constant-time; not meant for secrets.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace pursuit::core {

using Sha256Digest = std::array<uint8_t, 32>;

// Incremental hashing: Update any number of times, then Finish. Finish returns the digest and
// resets the object to the empty message, so it can be reused.
class Sha256 {
 public:
  Sha256() { Reset(); }
  void Update(std::string_view bytes);
  Sha256Digest Finish();

 private:
  void Reset();
  void Compress(const uint8_t* block);

  std::array<uint32_t, 8> state_{};
  std::array<uint8_t, 64> buffer_{};
  size_t buffered_ = 0;
  uint64_t length_bytes_ = 0;
};

// 64 lowercase hex characters.
std::string Sha256DigestHex(const Sha256Digest& digest);

// Hex digest of `bytes` in one call.
std::string Sha256Hex(std::string_view bytes);

}  // namespace pursuit::core
