#pragma once
// The leaf model of a hierarchical sampling tree (thesis Algorithm 10 FIT, §7.6.5): the samples
// reaching a leaf are clustered by mean shift on their 3-D offsets (bandwidth 0.01 m), and each
// cluster becomes one Gaussian component over the samples' partial pose q_l, weighted by the
// cluster's share of the samples. The offsets are only a proxy that keeps each cluster compact in
// angle space; a quaternion q_l is sign-aligned with its cluster's first sample before fitting.
// For nodes with several children (the wrist rotation: five finger roots; layer 4: two joints) the
// clusters are found in the space of all the children's offsets j_l (Algorithm 10 line 10), with
// the same kernel and bandwidth: a rotation of the palm about its centre moves the roots, not their
// mean.
// Payload: encode_gaussian_mixture (estimator/forest/gaussian_mixture_leaf.h).
#include <span>
#include <vector>

#include "estimator/forest/gaussian_mixture_leaf.h"
#include "estimator/forest/leaf_model.h"
#include "estimator/forest/mean_shift.h"

namespace handforge::estimator {

struct PartialPoseLeafOptions {
  MeanShiftOptions mean_shift = default_mean_shift();
  void validate() const;  // throws Error naming the field

  static MeanShiftOptions default_mean_shift() {
    MeanShiftOptions m;
    m.bandwidth_m = 0.01f;  // thesis §7.6.5
    m.max_modes = 4;        // components per leaf at most
    m.max_seeds = 16;
    return m;
  }
};

class PartialPoseLeaf final : public LeafModel {
 public:
  // params: dims floats per training sample (row s = q_l of sample s); must outlive the leaf.
  // min_std: added in quadrature to every component's spread along each parameter (> 0), so a
  // cluster of one sample, or of identical samples, has a covariance.
  PartialPoseLeaf(std::span<const float> params, int dims, bool quaternion, double min_std,
                  PartialPoseLeafOptions options);
  std::string name() const override { return "partial-pose-gmm"; }
  std::vector<float> fit(const TrainingSet& data, std::span<const uint32_t> samples,
                         generator::Rng& rng) const override;
  // The mixture itself (fit() encodes it).
  std::vector<GaussianComponent> fit_mixture(const TrainingSet& data, std::span<const uint32_t> samples) const;

 private:
  std::span<const float> params_;
  int dims_;
  bool quaternion_;
  double min_variance_;
  PartialPoseLeafOptions options_;
};

// One draw from a mixture: a component with probability proportional to its weight, then
// mean + L z, z ~ N(0, I). `mixture` must weigh more than 0.
Eigen::VectorXd sample_mixture(std::span<const GaussianComponent* const> mixture, double total_weight,
                               generator::Rng& rng);

}  // namespace handforge::estimator
