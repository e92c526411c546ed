#pragma once
// Private helpers for the PPO checkpoint format: native-endian fixed-size scalars and
// length-prefixed arrays. Every read names what it was reading when it fails, so a truncated or
// foreign file gives a message that says where it went wrong.

#include <Eigen/Dense>
#include <cstdint>
#include <istream>
#include <ostream>
#include <string>

#include "pursuit/core/errors.hpp"

namespace pursuit::learn::ppo_io {

template <typename T>
void WritePod(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
T ReadPod(std::istream& in, const char* what) {
  T value{};
  in.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!in) {
    throw core::UsageError(std::string("PPO checkpoint: stream ended while reading ") + what);
  }
  return value;
}

inline void WriteString(std::ostream& out, const std::string& s) {
  WritePod<uint64_t>(out, s.size());
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

inline std::string ReadString(std::istream& in, const char* what, uint64_t max_size = 1 << 20) {
  const auto n = ReadPod<uint64_t>(in, what);
  if (n > max_size) {
    throw core::UsageError(std::string("PPO checkpoint: implausible length ") + std::to_string(n) +
                           " for " + what);
  }
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  if (!in) {
    throw core::UsageError(std::string("PPO checkpoint: stream ended while reading ") + what);
  }
  return s;
}

template <typename Scalar>
void WriteVector(std::ostream& out, const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& v) {
  WritePod<uint64_t>(out, static_cast<uint64_t>(v.size()));
  WritePod<uint32_t>(out, static_cast<uint32_t>(sizeof(Scalar)));
  out.write(reinterpret_cast<const char*>(v.data()),
            static_cast<std::streamsize>(sizeof(Scalar) * static_cast<size_t>(v.size())));
}

// Reads a vector written by WriteVector and checks it has `expected_size` elements of this
// scalar type.
template <typename Scalar>
void ReadVector(std::istream& in, Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& v,
                Eigen::Index expected_size, const char* what) {
  const auto n = ReadPod<uint64_t>(in, what);
  const auto scalar_bytes = ReadPod<uint32_t>(in, what);
  if (n != static_cast<uint64_t>(expected_size) || scalar_bytes != sizeof(Scalar)) {
    throw core::UsageError(std::string("PPO checkpoint: ") + what + " has " + std::to_string(n) +
                           " values of " + std::to_string(scalar_bytes) + " bytes, expected " +
                           std::to_string(expected_size) + " of " + std::to_string(sizeof(Scalar)) +
                           " bytes (different configuration?)");
  }
  v.resize(expected_size);
  in.read(reinterpret_cast<char*>(v.data()),
          static_cast<std::streamsize>(sizeof(Scalar) * static_cast<size_t>(n)));
  if (!in) {
    throw core::UsageError(std::string("PPO checkpoint: stream ended while reading ") + what);
  }
}

// Writes/reads a short tag that marks the start of a section, so misaligned data is caught.
inline void WriteTag(std::ostream& out, const char (&tag)[5]) { out.write(tag, 4); }

inline void ExpectTag(std::istream& in, const char (&tag)[5], const char* what) {
  char got[4] = {0, 0, 0, 0};
  in.read(got, 4);
  if (!in || std::string(got, 4) != std::string(tag, 4)) {
    throw core::UsageError(std::string("PPO checkpoint: expected section '") + tag + "' (" + what +
                           ") but found something else: corrupt or not a PPO checkpoint");
  }
}

}  // namespace pursuit::learn::ppo_io
