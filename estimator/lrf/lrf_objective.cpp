#include "estimator/lrf/lrf_objective.h"

#include <algorithm>

namespace handforge::estimator {

void LatentOffsetObjective::offsets(const TrainingSet& data, uint32_t s, float* out) const {
  const float* x = data.sample_xyz.data() + 3 * static_cast<size_t>(s);
  const float* y = data.image_points.data() + static_cast<size_t>(data.samples[s].image) * data.target_dims();
  for (int c = 0; c < 2; ++c)
    for (int d = 0; d < 3; ++d) out[3 * c + d] = y[3 * vertex_[c] + d] - x[d];
}

void LatentOffsetObjective::row(const TrainingSet& data, uint32_t s, double* row) const {
  float t[6];
  offsets(data, s, t);
  row[0] = 1;
  double sq = 0;
  for (int d = 0; d < 6; ++d) {
    row[1 + d] = t[d];
    sq += static_cast<double>(t[d]) * t[d];
  }
  row[7] = sq;
}

namespace {
// Sum of squared deviations from the mean of a row sum.
double sum_squared_deviation(const double* r) {
  if (r[0] <= 0) return 0.0;
  double s2 = 0;
  for (int d = 0; d < 6; ++d) s2 += r[1 + d] * r[1 + d];
  return std::max(0.0, r[7] - s2 / r[0]);
}
}  // namespace

double LatentOffsetObjective::gain(const double* parent, const double* left, const double* right) const {
  if (parent[0] <= 0 || left[0] <= 0 || right[0] <= 0) return 0.0;
  return (sum_squared_deviation(parent) - sum_squared_deviation(left) - sum_squared_deviation(right)) / parent[0];
}

}  // namespace handforge::estimator
