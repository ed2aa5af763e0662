#pragma once
// The split search of an STR node for one task (str_quality.h): per-sample rows of the additive
// statistics that task's term needs (viewpoint or part counts of L, offset-vote or appearance
// variance rows), plus, for Q_tss, the real-synthetic pairs whose two patches are both in the node.
#include <span>
#include <utility>
#include <vector>

#include "estimator/forest/split_search.h"
#include "estimator/str/str_quality.h"
#include "estimator/str/str_training_set.h"

namespace handforge::estimator {

int str_row_size(StrTask task);
// row: str_row_size(task) doubles for sample s.
void str_row(const StrTrainingSet& data, StrTask task, uint32_t s, double* row);
// The task's term from side sums and the node's whole pairs / pairs the split cuts.
double str_gain(StrTask task, const StrQualityOptions& options, const double* parent, const double* left,
                const double* right, uint64_t pairs, uint64_t split_pairs);

// The gain of one given partition (left + right = the node), straight from the definitions.
double str_partition_gain(const StrTrainingSet& data, StrTask task, const StrQualityOptions& options,
                          std::span<const uint32_t> left, std::span<const uint32_t> right);

// Positions (i < j) in `samples` of the pairs of Psi with both patches among them.
std::vector<std::pair<uint32_t, uint32_t>> whole_pairs(const StrTrainingSet& data, std::span<const uint32_t> samples);

// Best (feature, threshold) for `task`: split_search.h's search, scored by the task's rows and
// gain, with the node's whole pairs for Q_tss; deterministic at any thread count.
SplitCandidate str_best_split(const StrTrainingSet& data, StrTask task, const StrQualityOptions& quality,
                              std::span<const uint32_t> samples, const SplitSearchOptions& options, generator::Rng& rng);

}  // namespace handforge::estimator
