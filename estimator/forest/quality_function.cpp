#include "estimator/forest/quality_function.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace handforge::estimator {

double entropy(const double* h, int count, double total) {
  if (total <= 0) return 0.0;
  double e = 0;
  for (int c = 0; c < count; ++c)
    if (h[c] > 0) {
      const double p = h[c] / total;
      e -= p * std::log(p);
    }
  return e;
}

namespace {

// Row: [weight, weighted one-hot of the label (label_count)].
class ClassEntropyObjective final : public NodeObjective {
 public:
  explicit ClassEntropyObjective(int classes) : classes_(classes) {}
  int row_size() const override { return 1 + classes_; }
  void row(const TrainingSet& data, uint32_t s, double* row) const override {
    const double w = data.weight(s);
    std::fill(row, row + 1 + classes_, 0.0);
    row[0] = w;
    row[1 + data.labels[s]] = w;
  }
  double gain(const double* parent, const double* left, const double* right) const override {
    const double n = parent[0];
    if (n <= 0 || left[0] <= 0 || right[0] <= 0) return 0.0;
    return entropy(parent + 1, classes_, n) - left[0] / n * entropy(left + 1, classes_, left[0]) -
           right[0] / n * entropy(right + 1, classes_, right[0]);
  }

 private:
  int classes_;
};

// Row: [weight, weighted target (dims), weighted squared norm of the target].
class TraceObjective final : public NodeObjective {
 public:
  explicit TraceObjective(int dims) : dims_(dims) {}
  int row_size() const override { return dims_ + 2; }
  void row(const TrainingSet& data, uint32_t s, double* row) const override {
    // Rows are computed once per node for its samples; a small stack buffer covers every target
    // size in use (63 for 21 joints), a heap one the rest.
    float small[256];
    std::vector<float> large;
    float* target = small;
    if (dims_ > 256) {
      large.resize(dims_);
      target = large.data();
    }
    data.target(s, target);
    const double w = data.weight(s);
    double sq = 0;
    for (int d = 0; d < dims_; ++d) {
      row[1 + d] = w * target[d];
      sq += static_cast<double>(target[d]) * target[d];
    }
    row[0] = w;
    row[dims_ + 1] = w * sq;
  }
  // Weighted sum of squared deviations from the mean: sum w |j|^2 - |sum w j|^2 / sum w.
  double sse(const double* r) const {
    if (r[0] <= 0) return 0.0;
    double s2 = 0;
    for (int d = 0; d < dims_; ++d) s2 += r[1 + d] * r[1 + d];
    return std::max(0.0, r[dims_ + 1] - s2 / r[0]);
  }
  double gain(const double* parent, const double* left, const double* right) const override {
    if (parent[0] <= 0 || left[0] <= 0 || right[0] <= 0) return 0.0;
    return (sse(parent) - sse(left) - sse(right)) / parent[0];
  }

 private:
  int dims_;
};

}  // namespace

std::unique_ptr<NodeObjective> InformationGain::objective(const TrainingSet& data, std::span<const uint32_t>,
                                                          generator::Rng&) const {
  return std::make_unique<ClassEntropyObjective>(data.label_count);
}

std::unique_ptr<NodeObjective> CovarianceTrace::objective(const TrainingSet& data, std::span<const uint32_t>,
                                                          generator::Rng&) const {
  return std::make_unique<TraceObjective>(data.target_dims());
}

}  // namespace handforge::estimator
