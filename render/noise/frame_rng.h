#pragma once
// Deterministic random numbers for one frame (docs/design.md §3 "Determinism"): every draw is a pure
// function of (run seed, frame index, stream, index), so a noise model can draw pixel (i, j)'s
// values in any order, on any thread, and get the same bytes. Counter-based (SplitMix64 finaliser
// of a keyed counter) rather than a sequential engine for exactly that reason; the normal draw is
// our own ziggurat (Marsaglia & Tsang 2000) because std::normal_distribution differs between
// standard libraries, and because Box-Muller's log and cos per pixel cost more than the rest of a
// noise model (a background plane puts noise on all 76,800 pixels of a 320x240 frame).
#include <cstdint>

#include "core/mix64.h"

namespace handforge::render {

// The draws of one stream of a frame: FrameRng::stream(s).normal(i) == FrameRng::normal(s, i). A
// per-pixel loop takes its stream once, so that the stream's keys are not re-derived per draw.
class RngStream {
 public:
  RngStream(uint64_t key, uint64_t retry_key) : key_(key), retry_key_(retry_key) {}

  uint64_t bits(uint64_t index) const { return mix64(key_ + index); }
  double uniform(uint64_t index) const;
  double normal(uint64_t index) const;

 private:
  uint64_t key_, retry_key_;
};

class FrameRng {
 public:
  FrameRng(uint64_t seed, uint64_t frame_index);

  // The draws of `stream` (a model's named purpose, e.g. "axial noise").
  RngStream stream(uint64_t stream) const;
  // 64 random bits for draw `index` of `stream`.
  uint64_t bits(uint64_t stream, uint64_t index) const { return mix64(stream_key(stream) + index); }
  // Uniform in [0, 1), 53 bits.
  double uniform(uint64_t stream, uint64_t index) const { return this->stream(stream).uniform(index); }
  // Standard normal N(0, 1) by the ziggurat method from draws of (stream, index) only.
  double normal(uint64_t stream, uint64_t index) const { return this->stream(stream).normal(index); }

  uint64_t key() const { return key_; }

 private:
  uint64_t stream_key(uint64_t stream) const { return mix64(key_ ^ mix64(stream)); }

  uint64_t key_;
};

}  // namespace handforge::render
