#pragma once
// Split search at one node (thesis Algorithm 1, lines 6-15; eq. 3.13): draw random candidate
// features (eq. 3.12 offsets) and, per feature, random thresholds taken from the responses of
// random samples of the node; score every (feature, threshold) with the node objective; keep the
// best. Statistics are binned: each sample's row is added to the bin between two thresholds and
// prefix sums give every threshold's left side, so a feature costs O(n (log T + row)) instead of
// O(n T row).
//
// Determinism: every random draw is made serially from the node's stream before the candidate
// features are evaluated in parallel; each feature's sums run serially in sample order; the best
// candidate is the largest gain, ties broken by the lower feature then threshold index. The result
// does not depend on the thread count.
#include <cstdint>
#include <functional>
#include <span>
#include <utility>
#include <vector>

#include "estimator/forest/quality_function.h"
#include "estimator/forest/training_set.h"
#include "generator/sampling/random.h"

namespace handforge::estimator {

struct SplitSearchOptions {
  int candidate_features = 200;  // features drawn per node (thesis LRF uses 2000 (f, t) pairs)
  int candidate_thresholds = 20; // thresholds per feature
  double offset_radius_m = 0.12; // probe offsets uniform in [-r, r]^2 m at the reference depth (a hand is ~0.19 m long)
  int min_child_samples = 1;     // a split leaving fewer samples (of the searched ones) on a side is not considered
  // Throws Error naming the option: counts >= 1, radius > 0 and finite.
  void validate() const;
};

struct SplitCandidate {
  bool valid = false;   // false: no candidate separated anything
  DepthFeature feature;
  float threshold = 0;  // m; right when response > threshold
  double gain = 0;
};

// What a search scores besides the features: each sample's row of additive statistics, and the
// gain of a partition from the parent's and the two sides' row sums. `cut_pairs` counts the
// `pairs` (positions in the searched samples) whose two samples the partition separates: STR's
// transductive term (eq. 5.5, estimator/str/str_split.h) is not a sum of rows and needs it; a
// NodeObjective has no pairs.
struct SplitScoring {
  int row_size = 0;
  std::function<void(uint32_t sample, double* row)> row;  // called from several threads
  std::function<double(const double* parent, const double* left, const double* right, uint64_t cut_pairs)> gain;
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
};

// samples: the node's samples to search with (already reservoir-sampled); rng: the node's stream.
SplitCandidate find_best_split(const TrainingSet& data, const SplitScoring& scoring, std::span<const uint32_t> samples,
                               const SplitSearchOptions& options, generator::Rng& rng);
// The same, scored by a node objective's rows and gain.
SplitCandidate find_best_split(const TrainingSet& data, const NodeObjective& objective,
                               std::span<const uint32_t> samples, const SplitSearchOptions& options,
                               generator::Rng& rng);

}  // namespace handforge::estimator
