#pragma once
// Grows one tree (thesis Algorithm 1) breadth-first: every node of a level is split in parallel
// (and, inside a node, its candidate features), then the children are appended to the flat node
// array in the order of their parents. Each node's random stream is seeded by the tree seed and
// the node's path from the root only, and its samples keep their order through stable
// partitioning, so the tree's bytes do not depend on how many threads ran.
//
// Per node: if more samples reach it than `node_reservoir`, the split is searched on a reservoir
// sample of them (thesis §5.4.2.1 / Girshick et al. 2011), but all of them are partitioned. A node
// becomes a leaf at max_depth, below 2 x min_samples_leaf samples, or when no candidate gains more
// than min_gain.
#include <cstdint>
#include <functional>
#include <span>

#include "estimator/forest/leaf_model.h"
#include "estimator/forest/quality_function.h"
#include "estimator/forest/split_search.h"
#include "estimator/forest/training_set.h"
#include "estimator/forest/tree.h"

namespace handforge::estimator {

struct TreeOptions {
  int max_depth = 20;          // root is depth 0; nodes at max_depth are leaves
  int min_samples_leaf = 2;    // fewest samples in a child of a split
  int node_reservoir = 20000;  // samples a node's split search evaluates at most (0 = all)
  double min_gain = 1e-9;      // a split must gain more than this (units of the quality function)
  SplitSearchOptions search;
  void validate() const;       // throws Error naming the option
};

// samples: indices into data.samples that this tree is grown from. on_level(depth) is called
// after each level is done (for progress), from the calling thread.
Tree train_tree(const TrainingSet& data, std::vector<uint32_t> samples, const QualityFunction& quality,
                const LeafModel& leaf_model, const TreeOptions& options, uint64_t seed,
                const std::function<void(int)>& on_level = {});

}  // namespace handforge::estimator
