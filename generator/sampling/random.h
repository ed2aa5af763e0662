#pragma once
// Platform-stable random draws for the samplers (docs/design.md §3: frame i depends on (seed, i) only).
//
// std::mt19937_64's output sequence is fixed by the C++ standard, but the std:: distributions are
// implementation-defined, so every distribution used by the generator is written here on top of the
// raw 64-bit output. The floating-point functions used (sqrt, log) are the only platform inputs.
#include <cstdint>
#include <random>

#include "generator/frame_seed.h"

namespace handforge::generator {

// Stream ids of frame_seed(run_seed, index, stream): one per independent decision of a frame, so
// changing how many draws one decision makes never shifts another one. Re-draws (rejection
// attempts) use sub-streams: attempt k of stream s draws from stream_seed(run, index, s, k).
enum Stream : uint64_t {
  kStreamShape = 1,
  kStreamPose = 2,
  kStreamView = 3,
  kStreamPlacement = 4,
  kStreamScene = 5,
  kStreamNoise = 6,
  kStreamSequence = 7,          // per-sequence draws (shape, centre of the position box)
  kStreamSequenceView = 8,      // view / position keyframes of a sequence
  kStreamSequencePose = 9,      // articulation keyframes of a sequence
  kStreamSequenceScene = 10,    // forearm / background of a sequence
  kStreamClutter = 11,          // clutter objects of a frame (clutter_sampler.h)
  kStreamSequenceClutter = 12,  // clutter objects of a sequence
};

// Seed of attempt `attempt` of a stream (attempt 0 is frame_seed(run, index, stream) itself).
inline constexpr uint64_t stream_seed(uint64_t run_seed, uint64_t index, uint64_t stream,
                                      uint64_t attempt = 0) {
  return frame_seed(run_seed, index, stream | (attempt << 8));
}

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}

  uint64_t bits() { return engine_(); }
  // Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi) (lo when lo == hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  // Uniform integer in [0, n), n >= 1, without modulo bias (rejection of the top remainder).
  uint64_t below(uint64_t n);
  bool bernoulli(double p) { return uniform01() < p; }
  // Standard normal (Marsaglia polar method; one value per call, no cached state).
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  // Normal(mean, sigma) restricted to [lo, hi] by rejection; after 32 rejections (a window far in
  // the tail) a uniform draw in [lo, hi]. Requires lo <= hi.
  double truncated_normal(double mean, double sigma, double lo, double hi);

 private:
  std::mt19937_64 engine_;
};

}  // namespace handforge::generator
