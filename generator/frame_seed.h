#pragma once
// Every random draw for frame i comes from a generator seeded by (run seed, i) only (docs/design.md §3),
// so output bytes do not depend on thread count, shard split, or interruption and resume.
#include <cstdint>

#include "core/mix64.h"

namespace handforge::generator {

// The seed of one stream of frame `index` of a run: distinct streams (pose, view, shape, noise)
// of the same frame get distinct seeds.
inline constexpr uint64_t frame_seed(uint64_t run_seed, uint64_t index, uint64_t stream = 0) {
  return mix64(mix64(mix64(run_seed) ^ index) ^ (stream * 0xd1b54a32d192ed03ULL));
}

}  // namespace handforge::generator
