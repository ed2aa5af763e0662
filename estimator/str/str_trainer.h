#pragma once
// Grows the STR forest (thesis §5.4.2, Algorithm 3). The tree growth is the generic one of
// estimator/forest/ (breadth-first, per-node random streams from the node's path, reservoir-sampled
// split search, stable partitioning; tree_trainer.h), with STR's own split search: eq. 5.5's
// transductive term counts the real-synthetic pairs a threshold cuts, which is not a sum of
// per-sample rows, so the generic binned search cannot score it. Per node:
//   1. the task: Q_tss with probability tss_probability (eq. 5.3), else Q_apj's a and b of the
//      node's phase: its parent's, moved on by the viewpoint and part margins of the node's
//      labelled patches (eq. 5.6-5.9, Algorithm 3; str_quality.h node_phase), so a tree classifies
//      viewpoints at its top, parts in its middle and regresses offsets at its bottom;
//   2. random features and thresholds (eq. 3.12, Algorithm 1), each scored by that task's term
//      (str_quality.h); Q_t's pair cuts come from a difference array over the threshold bins;
//   3. the best one splits the node, or the node becomes a leaf.
// Leaves (StrLeafLayout): the viewpoint histogram and the part histogram of the labelled patches
// (eq. 3.2) and per joint the densest mean-shift mode of their offset votes (Girshick et al. 2011),
// optionally down-weighted by the leaf's labelled share (StrForestOptions::labelled_share_votes).
// The same seed gives the same trees at any thread count and tree shard split.
#include <cstddef>

#include "estimator/forest/forest.h"
#include "estimator/forest/forest_trainer.h"
#include "estimator/forest/offset_modes_leaf.h"
#include "estimator/str/str_quality.h"
#include "estimator/str/str_training_set.h"

namespace handforge::estimator {

struct StrTreeTaskCounts {
  uint64_t nodes[4] = {};  // split nodes per StrTask
};

// Leaf payload: kViewpoints + kParts floats of histograms, then offset modes (offset_modes_leaf.h).
struct StrLeafLayout {
  static constexpr size_t kViewpointOffset = 0;
  static size_t part_offset();
  static size_t votes_offset();
  static size_t size(int modes);
};

struct StrForestOptions {
  ForestOptions forest;         // trees, seed, threads, samples per tree, tree growth, tree shard
  StrQualityOptions quality;
  OffsetModesOptions leaf;
  // Leaf votes (a choice the thesis does not make): false, the thesis' Hough votes of L, each mode
  // weighted by its share of the leaf's labelled patches, so a leaf of 2 labelled and 30
  // unlabelled real patches votes as surely as one of 32 labelled; true, that weight times the
  // labelled share of the leaf's patches, so a leaf that holds mostly R_u (real appearance the
  // labels did not reach) votes weakly.
  bool labelled_share_votes = false;
  void validate() const;        // throws Error naming the field
};

Forest train_str_forest(const StrTrainingSet& data, const StrForestOptions& options, ForestSummary* summary = nullptr,
                        StrTreeTaskCounts* tasks = nullptr);

}  // namespace handforge::estimator
