#pragma once
// Trains a forest: each tree from its own reservoir sample of the training samples (thesis
// §5.4.2.1: "each decision tree is trained on a subset of the training dataset D created by
// reservoir sampling"), trees grown in parallel with TBB and each tree's levels, nodes and
// candidate features in parallel inside it. Deterministic: tree t's samples and every node's
// draws come from (seed, t, node path) only, all sums run in a fixed order, so the same seed gives
// the same trees — and the same model bytes — at any thread count and any tree shard split.
#include <cstdint>
#include <string>

#include "core/shard.h"
#include "estimator/forest/forest.h"
#include "estimator/forest/leaf_model.h"
#include "estimator/forest/quality_function.h"
#include "estimator/forest/training_set.h"
#include "estimator/forest/tree_trainer.h"

namespace handforge::estimator {

struct ForestOptions {
  int trees = 3;                  // T
  uint64_t seed = 0;              // run seed
  int threads = 0;                // worker threads; 0 = all cores (the result does not depend on it)
  // Grow only trees [shard.first(trees), shard.end(trees)) of the T-tree run: tree t is the same
  // in every split, so the shards' trees joined in order are the whole forest (core/shard.h).
  ShardSpec shard;
  size_t samples_per_tree = 0;    // reservoir sample of the training samples per tree; 0 = all
  TreeOptions tree;
  bool progress = false;          // progress bar on stderr (core/progress.h)
  std::string progress_label = "train";
  void validate() const;          // throws Error naming the option
};

struct ForestSummary {
  int trees = 0, threads = 0;     // trees grown (the shard's)
  uint64_t samples = 0;           // training samples available
  uint64_t samples_per_tree = 0;  // used per tree
  uint64_t nodes = 0, leaves = 0;
  uint32_t max_depth = 0;
  double seconds = 0;
};

Forest train_forest(const TrainingSet& data, const QualityFunction& quality, const LeafModel& leaf_model,
                    const ForestOptions& options, ForestSummary* summary = nullptr);

}  // namespace handforge::estimator
