#pragma once
// Split quality as a plug-in (thesis §3.4, eq. 3.13: f* = argmax_f Q(D, f)).
//
// The split search (split_search.h) works on additive statistics: every sample contributes a row
// of numbers, the rows of the samples on each side of a threshold are summed, and the node
// objective scores (parent, left, right) sums. Information gain (eq. 3.1) uses weighted class
// counts, the trace of covariance (eq. 3.3 / 3.4) uses weight, weighted sum and weighted squared
// norm of the targets. Hybrids are concatenations of rows with a combined score.
//
// Why a per-node objective: the STR forest (thesis §5.4.2, eq. 5.3) picks Q_apj or Q_tss at random
// at every node and sets the weights alpha, beta of Q_apj from the node's viewpoint / part margins
// (eq. 5.6-5.9); LRF's eq. 6.4 regresses different 6-D offsets at every stage. A QualityFunction is
// therefore a factory that sees the node's samples and its random stream and returns the
// objective for that node. STR's transductive term Q_t (eq. 5.5) is not additive: it counts the
// real-synthetic pairs a threshold cuts, which no per-sample row sums, so the STR forest has its own
// split search (estimator/str/str_split.h).
#include <memory>
#include <span>
#include <string>

#include "estimator/forest/training_set.h"
#include "generator/sampling/random.h"

namespace handforge::estimator {

class NodeObjective {
 public:
  virtual ~NodeObjective() = default;
  // Numbers per sample row.
  virtual int row_size() const = 0;
  // row: row_size() doubles, overwritten with sample s's additive statistics.
  virtual void row(const TrainingSet& data, uint32_t s, double* row) const = 0;
  // Quality of splitting `parent` into `left` + `right` (row sums; left + right = parent).
  // Larger is better; a split that separates nothing scores 0.
  virtual double gain(const double* parent, const double* left, const double* right) const = 0;
};

class QualityFunction {
 public:
  virtual ~QualityFunction() = default;
  virtual std::string name() const = 0;
  // samples: the node's (reservoir-sampled) samples; rng: the node's own random stream.
  virtual std::unique_ptr<NodeObjective> objective(const TrainingSet& data, std::span<const uint32_t> samples,
                                                   generator::Rng& rng) const = 0;
};

// Eq. 3.1: Q = H(D) - sum_k |D_k| / |D| H(D_k), Shannon entropy of the (weighted) class
// histogram of TrainingSet::labels.
class InformationGain final : public QualityFunction {
 public:
  std::string name() const override { return "information-gain"; }
  std::unique_ptr<NodeObjective> objective(const TrainingSet& data, std::span<const uint32_t> samples,
                                           generator::Rng& rng) const override;
};

// Eq. 3.3 / 3.4: Q = tr cov(D) - sum_k |D_k| / |D| tr cov(D_k) on the regression targets, with the
// dimensions treated as independent (the trace, not the determinant). Eq. 3.4 writes tr cov as the
// sum of squared deviations; we use the per-sample mean of it (the variance), with which the
// weighting |D_k| / |D| of eq. 3.3 gives the usual reduction (SSE(D) - SSE(D_l) - SSE(D_r)) / |D|.
class CovarianceTrace final : public QualityFunction {
 public:
  std::string name() const override { return "covariance-trace"; }
  std::unique_ptr<NodeObjective> objective(const TrainingSet& data, std::span<const uint32_t> samples,
                                           generator::Rng& rng) const override;
};

// Shannon entropy (nats) of a histogram of `count` weights summing to `total`.
double entropy(const double* histogram, int count, double total);

}  // namespace handforge::estimator
