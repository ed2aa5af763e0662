#pragma once
// The project's one bit mixer: seeds of frames, noise streams and tree nodes are all derived with it
// (docs/design.md "Determinism"), so every derived seed is a pure function of its inputs.
#include <cstdint>

namespace handforge {

// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijection of 64-bit words with full avalanche.
inline constexpr uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace handforge
