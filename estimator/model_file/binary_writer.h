#pragma once
// Little-endian binary encoding of model payloads (model_file.h). Fixed-width integers and IEEE
// floats only, written byte by byte, so a model file reads the same on every platform.
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

namespace handforge::estimator {

class BinaryWriter {
 public:
  void u8(uint8_t v) { bytes_.push_back(v); }
  void u32(uint32_t v) { put(v, 4); }
  void u64(uint64_t v) { put(v, 8); }
  void i64(int64_t v) { put(static_cast<uint64_t>(v), 8); }
  void f32(float v) {
    uint32_t b;
    std::memcpy(&b, &v, 4);
    put(b, 4);
  }
  void f64(double v) {
    uint64_t b;
    std::memcpy(&b, &v, 8);
    put(b, 8);
  }
  // Length-prefixed (u32) UTF-8 string.
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  // Length-prefixed (u64) float array.
  void f32s(std::span<const float> v) {
    u64(v.size());
    for (float x : v) f32(x);
  }
  const std::vector<uint8_t>& bytes() const { return bytes_; }
  std::vector<uint8_t>& bytes() { return bytes_; }

 private:
  void put(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t> bytes_;
};

}  // namespace handforge::estimator
