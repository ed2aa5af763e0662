#pragma once
// Bounds-checked reader of BinaryWriter payloads. Every read checks the remaining length first and
// throws Error "<file>: truncated at byte N reading <field>" — a damaged model is refused before
// any index taken from it is used. Counts read from the file are checked against the bytes left
// (count(), counted()) so that a corrupt length cannot make the reader allocate gigabytes.
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "core/error.h"

namespace handforge::estimator {

class BinaryReader {
 public:
  // bytes must outlive the reader; `what` (the file name) prefixes every error.
  BinaryReader(std::span<const uint8_t> bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}

  uint8_t u8(const char* field) { return static_cast<uint8_t>(get(1, field)); }
  uint32_t u32(const char* field) { return static_cast<uint32_t>(get(4, field)); }
  uint64_t u64(const char* field) { return get(8, field); }
  int64_t i64(const char* field) { return static_cast<int64_t>(get(8, field)); }
  float f32(const char* field) {
    const uint32_t b = static_cast<uint32_t>(get(4, field));
    float v;
    std::memcpy(&v, &b, 4);
    return v;
  }
  double f64(const char* field) {
    const uint64_t b = get(8, field);
    double v;
    std::memcpy(&v, &b, 8);
    return v;
  }
  std::string str(const char* field) {
    const uint64_t n = counted(u32(field), 1, field);
    std::string s(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  std::vector<float> f32s(const char* field) {
    const uint64_t n = counted(u64(field), 4, field);
    std::vector<float> v(n);
    for (auto& x : v) x = f32(field);
    return v;
  }
  // A count of items of `item_bytes` each that must still fit in the remaining bytes.
  uint64_t counted(uint64_t count, uint64_t item_bytes, const char* field) {
    if (item_bytes && count > remaining() / item_bytes)
      fail(std::string(field) + ": count " + std::to_string(count) + " exceeds the " + std::to_string(remaining()) +
           " bytes left");
    return count;
  }
  // A value that must lie in [lo, hi].
  uint64_t in_range(uint64_t value, uint64_t lo, uint64_t hi, const char* field) {
    if (value < lo || value > hi)
      fail(std::string(field) + " " + std::to_string(value) + ", expected " + std::to_string(lo) + ".." +
           std::to_string(hi));
    return value;
  }
  size_t position() const { return pos_; }
  size_t remaining() const { return bytes_.size() - pos_; }
  // Throws unless every byte was read (trailing garbage is corruption too).
  void expect_end() const {
    if (remaining())
      fail(std::to_string(remaining()) + " unexpected bytes after the model at byte " + std::to_string(pos_));
  }
  [[noreturn]] void fail(const std::string& message) const { throw Error(what_ + ": " + message); }
  const std::string& what() const { return what_; }

 private:
  uint64_t get(int n, const char* field) {
    if (remaining() < static_cast<size_t>(n))
      fail("truncated at byte " + std::to_string(pos_) + " reading " + field);
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(bytes_[pos_ + i]) << (8 * i);
    pos_ += n;
    return v;
  }
  std::span<const uint8_t> bytes_;
  std::string what_;
  size_t pos_ = 0;
};

}  // namespace handforge::estimator
