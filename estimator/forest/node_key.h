#pragma once
// The random stream of a tree node is a pure function of its path from the root, not of the order
// in which nodes are trained, so a tree is the same at any thread count (docs/design.md
// "Determinism").
#include <cstdint>

#include "core/mix64.h"

namespace handforge::estimator {

// Path key of child `side` of the node with key `parent`; the root's key comes from the tree's seed.
inline uint64_t child_key(uint64_t parent, int side) { return mix64(parent * 2 + 1 + side); }

}  // namespace handforge::estimator
