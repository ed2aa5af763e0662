#pragma once
// A decision forest: independently grown trees (thesis §3.1, Breiman 2001) whose leaf payloads
// the owning estimator aggregates (eq. 3.2 for histograms, mean shift for votes).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "estimator/forest/tree.h"

namespace handforge::estimator {

struct Forest {
  std::vector<Tree> trees;

  struct Shape {
    uint64_t nodes = 0, leaves = 0, forks = 0;
    uint32_t max_depth = 0;
  };
  Shape shape() const {
    Shape s;
    for (const Tree& t : trees) {
      const Tree::Shape ts = t.shape();
      s.nodes += ts.nodes;
      s.leaves += ts.leaves;
      s.forks += ts.forks;
      s.max_depth = std::max(s.max_depth, ts.max_depth);
    }
    return s;
  }
};

}  // namespace handforge::estimator
