#pragma once
// Private to libs/learn: little-endian binary writer/reader for checkpoints. The reader checks
// every read against the data's end and throws std::invalid_argument naming what was being read.

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace pursuit::learn::detail {

static_assert(std::endian::native == std::endian::little,
              "checkpoint codec assumes a little-endian host");

// FNV-1a, 64 bit.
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
    throw std::invalid_argument(context_ + ": " + problem);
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

}  // namespace pursuit::learn::detail
