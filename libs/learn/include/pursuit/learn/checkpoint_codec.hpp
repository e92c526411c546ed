#pragma once
// The one binary codec of learner checkpoints, and the one error they throw. Every learner's
// format (wfnn_checkpoint.cpp, ppo_learner.cpp with its networks, Adam and normaliser) is
// written with these: little-endian fixed-size scalars, length-prefixed strings and vectors,
// four-letter section tags. Every read is checked against the data's end and names what it was
// reading when it fails, so a truncated or foreign file says where it went wrong.
//
// Two faces of the same encoding: ByteWriter/ByteReader over a string (a whole checkpoint in
// memory), and the stream functions for formats written piece by piece to a std::ostream.

#include <Eigen/Dense>

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "pursuit/core/errors.hpp"

namespace pursuit::learn {

// A checkpoint that cannot be read: malformed, truncated, of another format or version, or for
// other observation/action sizes than asked. A usage error: the person gave the wrong file.
class CheckpointFormatError : public core::UsageError {
 public:
  using core::UsageError::UsageError;
};

namespace codec {

static_assert(std::endian::native == std::endian::little,
              "checkpoint codec assumes a little-endian host");

// FNV-1a, 64 bit: a checkpoint's checksum.
inline uint64_t Fnv1a64(std::string_view bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

class ByteWriter {
 public:
  template <typename T>
  void Put(T value) {
    static_assert(std::is_arithmetic_v<T>);
    std::array<char, sizeof(T)> raw{};
    std::memcpy(raw.data(), &value, sizeof(T));
    out_.append(raw.data(), raw.size());
  }
  void PutString(std::string_view s) {
    Put<uint32_t>(static_cast<uint32_t>(s.size()));
    out_.append(s.data(), s.size());
  }
  void PutRaw(std::string_view s) { out_.append(s.data(), s.size()); }
  std::string& Bytes() { return out_; }

 private:
  std::string out_;
};

class ByteReader {
 public:
  // `context` starts every error message (e.g. "wfnn checkpoint").
  ByteReader(std::string_view data, std::string context)
      : data_(data), context_(std::move(context)) {}

  template <typename T>
  T Get(const char* what) {
    static_assert(std::is_arithmetic_v<T>);
    Need(sizeof(T), what);
    T value;
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::string GetString(const char* what) {
    const auto n = Get<uint32_t>(what);
    Need(n, what);
    std::string s(data_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  std::string_view GetRaw(std::size_t n, const char* what) {
    Need(n, what);
    const std::string_view s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::size_t Position() const { return pos_; }
  std::size_t Remaining() const { return data_.size() - pos_; }
  [[noreturn]] void Fail(const std::string& problem) const {
    throw CheckpointFormatError(context_ + ": " + problem);
  }

 private:
  void Need(std::size_t n, const char* what) const {
    if (n > data_.size() - pos_) {
      Fail(std::string("truncated data reading ") + what + " (needed " + std::to_string(n) +
           " bytes at offset " + std::to_string(pos_) + " of " + std::to_string(data_.size()) +
           ")");
    }
  }

  std::string_view data_;
  std::size_t pos_ = 0;
  std::string context_;
};

// The stream face. Errors start with "PPO checkpoint: " (the format written this way).

[[noreturn]] inline void StreamFail(const std::string& problem) {
  throw CheckpointFormatError("PPO checkpoint: " + problem);
}

template <typename T>
void WritePod(std::ostream& out, const T& value) {
  static_assert(std::is_arithmetic_v<T>);
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
T ReadPod(std::istream& in, const char* what) {
  static_assert(std::is_arithmetic_v<T>);
  T value{};
  in.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!in) StreamFail(std::string("stream ended while reading ") + what);
  return value;
}

inline void WriteString(std::ostream& out, const std::string& s) {
  WritePod<uint64_t>(out, s.size());
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

inline std::string ReadString(std::istream& in, const char* what, uint64_t max_size = 1 << 20) {
  const auto n = ReadPod<uint64_t>(in, what);
  if (n > max_size) StreamFail("implausible length " + std::to_string(n) + " for " + what);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  if (!in) StreamFail(std::string("stream ended while reading ") + what);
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
    StreamFail(std::string(what) + " has " + std::to_string(n) + " values of " +
               std::to_string(scalar_bytes) + " bytes, expected " +
               std::to_string(expected_size) + " of " + std::to_string(sizeof(Scalar)) +
               " bytes (different configuration?)");
  }
  v.resize(expected_size);
  in.read(reinterpret_cast<char*>(v.data()),
          static_cast<std::streamsize>(sizeof(Scalar) * static_cast<size_t>(n)));
  if (!in) StreamFail(std::string("stream ended while reading ") + what);
}

// A short tag that marks the start of a section, so misaligned data is caught.
inline void WriteTag(std::ostream& out, const char (&tag)[5]) { out.write(tag, 4); }

inline void ExpectTag(std::istream& in, const char (&tag)[5], const char* what) {
  char got[4] = {0, 0, 0, 0};
  in.read(got, 4);
  if (!in || std::string(got, 4) != std::string(tag, 4)) {
    StreamFail(std::string("expected section '") + tag + "' (" + what +
               ") but found something else: corrupt or not a PPO checkpoint");
  }
}

}  // namespace codec
}  // namespace pursuit::learn
