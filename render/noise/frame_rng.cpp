#include "render/noise/frame_rng.h"

#include <cmath>
#include <numbers>

namespace handforge::render {

namespace {

constexpr double kTwoPow53Inv = 1.0 / 9007199254740992.0;  // 2^-53
// Draw k > 0 of a normal (the ziggurat's rare retries) comes from this sub-stream of its stream.
constexpr uint64_t kRetryStream = 0xD1B54A32D192ED03ull;

// Marsaglia & Tsang (2000), "The Ziggurat Method for Generating Random Variables", 128 layers of
// equal area v under the density exp(-x^2 / 2); layer 0 is the base strip plus the tail beyond r.
struct Ziggurat {
  static constexpr int kLayers = 128;
  static constexpr double kR = 3.442619855899;            // start of the tail
  static constexpr double kArea = 9.91256303526217e-3;    // area of each layer
  static constexpr double kScale = 2147483648.0;          // 2^31: draws are signed 32-bit
  uint32_t k[kLayers];   // |j| < k[i]: the point is inside layer i's rectangle's core, accept at once
  double w[kLayers];     // x = j * w[i]
  double f[kLayers];     // density at the layer's right edge

  Ziggurat() {
    double d = kR, t = kR;
    const double q = kArea / std::exp(-0.5 * d * d);
    k[0] = static_cast<uint32_t>((d / q) * kScale);
    k[1] = 0;
    w[0] = q / kScale;
    w[kLayers - 1] = d / kScale;
    f[0] = 1.0;
    f[kLayers - 1] = std::exp(-0.5 * d * d);
    for (int i = kLayers - 2; i >= 1; --i) {
      d = std::sqrt(-2.0 * std::log(kArea / d + std::exp(-0.5 * d * d)));
      k[i + 1] = static_cast<uint32_t>((d / t) * kScale);
      t = d;
      f[i] = std::exp(-0.5 * d * d);
      w[i] = d / kScale;
    }
  }
};

const Ziggurat& ziggurat() {
  static const Ziggurat z;
  return z;
}

double open_uniform(uint64_t bits) {  // (0, 1]
  return static_cast<double>((bits >> 11) + 1) * kTwoPow53Inv;
}

}  // namespace

FrameRng::FrameRng(uint64_t seed, uint64_t frame_index)
    // Nested mixing: (seed, frame) pairs that differ in any bit give unrelated keys.
    : key_(mix64(mix64(seed) ^ mix64(frame_index + 0x632BE59BD9B4E019ull))) {}

RngStream FrameRng::stream(uint64_t stream) const {
  return RngStream(stream_key(stream), stream_key(stream ^ kRetryStream));
}

double RngStream::uniform(uint64_t index) const {
  return static_cast<double>(bits(index) >> 11) * kTwoPow53Inv;
}

double RngStream::normal(uint64_t index) const {
  const Ziggurat& z = ziggurat();
  uint64_t b = bits(index);
  uint64_t retry = 0;
  // Further 64-bit words of this draw, for the rare rejections (~1.2% of draws).
  auto next = [&] { return mix64(retry_key_ + index * 0x9E3779B97F4A7C15ull + ++retry); };
  for (;;) {
    const auto j = static_cast<int32_t>(static_cast<uint32_t>(b));
    const int i = static_cast<int>((b >> 32) & (Ziggurat::kLayers - 1));
    const uint32_t magnitude = j < 0 ? 0u - static_cast<uint32_t>(j) : static_cast<uint32_t>(j);
    const double x = j * z.w[i];
    if (magnitude < z.k[i]) return x;  // inside the rectangle: ~98.8% of draws end here
    if (i == 0) {
      // The tail beyond r (Marsaglia 1964): x = -ln(u1) / r until 2 * (-ln u2) > x^2.
      double tx, ty;
      do {
        tx = -std::log(open_uniform(next())) / Ziggurat::kR;
        ty = -std::log(open_uniform(next()));
      } while (ty + ty < tx * tx);
      return j > 0 ? Ziggurat::kR + tx : -Ziggurat::kR - tx;
    }
    // The wedge between the rectangle and the curve.
    if (z.f[i] + open_uniform(next()) * (z.f[i - 1] - z.f[i]) < std::exp(-0.5 * x * x)) return x;
    b = next();
  }
}

}  // namespace handforge::render
