#pragma once
// Every random draw for frame i comes from a generator seeded by (run seed, i) only (DESIGN.md §3),
// so output bytes do not depend on thread count, shard split, or interruption and resume.
#include <cstdint>

namespace handforge::generator {

// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective mix of 64 bits.
inline constexpr uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The seed of one stream of frame `index` of a run: distinct streams (pose, view, shape, noise)
// of the same frame get distinct seeds.
inline constexpr uint64_t frame_seed(uint64_t run_seed, uint64_t index, uint64_t stream = 0) {
  return splitmix64(splitmix64(splitmix64(run_seed) ^ index) ^ (stream * 0xd1b54a32d192ed03ULL));
}

}  // namespace handforge::generator
