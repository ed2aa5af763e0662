#pragma once
// The split quality of an LRF stage (thesis eq. 6.4):
//     Q_k(D) = tr cov(D_k) - sum_{i in lc, rc} |D_i| / |D| tr cov(D_i,k),
// where cov is taken over the 6-D vectors (x_lc(k) - x_k) || (x_rc(k) - x_k): the offsets from the
// sample's current position x_k (TrainingSet::sample_xyz) to the true positions of vertex k's two
// children (TrainingSet::image_points, one point per LTM vertex). The same objective grows the
// cascaded error regressor's layers (§6.5.1): its targets, the errors of the division's estimate,
// differ from these offsets by a constant per node, which leaves every covariance unchanged.
#include "estimator/forest/quality_function.h"

namespace handforge::estimator {

class LatentOffsetObjective final : public NodeObjective {
 public:
  LatentOffsetObjective(int left_vertex, int right_vertex) : vertex_{left_vertex, right_vertex} {}
  // Row: [1, 6-D offset, its squared norm].
  int row_size() const override { return 8; }
  void row(const TrainingSet& data, uint32_t s, double* row) const override;
  double gain(const double* parent, const double* left, const double* right) const override;
  // The 6-D target of sample s (m).
  void offsets(const TrainingSet& data, uint32_t s, float* out6) const;

 private:
  int vertex_[2];
};

}  // namespace handforge::estimator
