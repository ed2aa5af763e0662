#include "render/noise/frame_rng.h"

#include <cmath>
#include <numbers>

namespace handforge::render {

namespace {
constexpr double kTwoPow53Inv = 1.0 / 9007199254740992.0;  // 2^-53
// Tag separating the second uniform of a Box-Muller pair from the first.
constexpr uint64_t kSecondUniform = 0xD1B54A32D192ED03ull;
}  // namespace

FrameRng::FrameRng(uint64_t seed, uint64_t frame_index)
    // Nested mixing: (seed, frame) pairs that differ in any bit give unrelated keys.
    : key_(mix64(mix64(seed) ^ mix64(frame_index + 0x632BE59BD9B4E019ull))) {}

uint64_t FrameRng::bits(uint64_t stream, uint64_t index) const {
  return mix64(mix64(key_ ^ mix64(stream)) + index);
}

double FrameRng::uniform(uint64_t stream, uint64_t index) const {
  return static_cast<double>(bits(stream, index) >> 11) * kTwoPow53Inv;
}

double FrameRng::normal(uint64_t stream, uint64_t index) const {
  // u1 in (0, 1] so log(u1) is finite; u2 in [0, 1).
  const double u1 = static_cast<double>((bits(stream, index) >> 11) + 1) * kTwoPow53Inv;
  const double u2 = static_cast<double>(bits(stream ^ kSecondUniform, index) >> 11) * kTwoPow53Inv;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace handforge::render
