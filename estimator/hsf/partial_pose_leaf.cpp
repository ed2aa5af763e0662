#include "estimator/hsf/partial_pose_leaf.h"

#include <Eigen/Cholesky>

#include "core/error.h"

namespace handforge::estimator {

namespace {

// The 3-D proxy of sample s: the mean of its children's offsets from the evaluation point.
Eigen::Vector3f mean_offset(const TrainingSet& data, uint32_t s, std::vector<float>& scratch) {
  data.target(s, scratch.data());
  Eigen::Vector3f m = Eigen::Vector3f::Zero();
  for (int k = 0; k < data.target_points; ++k) m += Eigen::Vector3f(scratch[3 * k], scratch[3 * k + 1], scratch[3 * k + 2]);
  return m / static_cast<float>(data.target_points);
}

// Index of the nearest mode of each point.
std::vector<int> nearest_modes(const std::vector<WeightedPoint>& points, const std::vector<Mode>& modes) {
  std::vector<int> cluster(points.size(), 0);
  for (size_t i = 0; i < points.size(); ++i) {
    float best = std::numeric_limits<float>::infinity();
    for (size_t m = 0; m < modes.size(); ++m) {
      const float d = (points[i].xyz - modes[m].xyz).squaredNorm();
      if (d < best) best = d, cluster[i] = static_cast<int>(m);
    }
  }
  return cluster;
}

}  // namespace

void PartialPoseLeafOptions::validate() const {
  if (!(mean_shift.bandwidth_m > 0))
    throw Error("hsf leaf bandwidth " + std::to_string(mean_shift.bandwidth_m) + " m, expected > 0");
  if (mean_shift.max_modes < 1 || mean_shift.max_modes > 64)
    throw Error("hsf leaf components " + std::to_string(mean_shift.max_modes) + ", expected 1..64");
}

PartialPoseLeaf::PartialPoseLeaf(std::span<const float> params, int dims, bool quaternion, double min_std,
                                 PartialPoseLeafOptions options)
    : params_(params), dims_(dims), quaternion_(quaternion), min_variance_(min_std * min_std), options_(options) {
  options_.validate();
  if (!(min_std > 0)) throw Error("hsf leaf min_std " + std::to_string(min_std) + ", expected > 0");
}

std::vector<GaussianComponent> PartialPoseLeaf::fit_mixture(const TrainingSet& data,
                                                            std::span<const uint32_t> samples) const {
  std::vector<float> scratch(data.target_dims());
  std::vector<WeightedPoint> points(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) points[i] = {mean_offset(data, samples[i], scratch), data.weight(samples[i])};
  std::vector<Mode> modes = mean_shift_modes(points, options_.mean_shift);
  if (modes.empty()) modes.push_back({points[0].xyz, 0, 1});
  const std::vector<int> cluster = nearest_modes(points, modes);

  const int d = dims_;
  std::vector<GaussianComponent> mixture;
  double total = 0;
  for (const WeightedPoint& p : points) total += p.weight;
  for (size_t m = 0; m < modes.size(); ++m) {
    double w = 0;
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(d);
    Eigen::MatrixXd outer = Eigen::MatrixXd::Zero(d, d);
    Eigen::VectorXd reference;  // the cluster's first sample: quaternion signs are aligned with it
    for (size_t i = 0; i < samples.size(); ++i) {
      if (cluster[i] != static_cast<int>(m)) continue;
      Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXf>(params_.data() + static_cast<size_t>(samples[i]) * d, d).cast<double>();
      if (quaternion_) {
        if (reference.size() == 0) reference = q;
        if (q.dot(reference) < 0) q = -q;
      }
      w += points[i].weight;
      sum += points[i].weight * q;
      outer += points[i].weight * q * q.transpose();
    }
    if (!(w > 0)) continue;
    GaussianComponent c;
    c.weight = w / total;
    c.mean = sum / w;
    Eigen::MatrixXd cov = outer / w - c.mean * c.mean.transpose();
    cov.diagonal().array() += min_variance_;
    c.chol = Eigen::LLT<Eigen::MatrixXd>(cov).matrixL();
    mixture.push_back(std::move(c));
  }
  return mixture;
}

std::vector<float> PartialPoseLeaf::fit(const TrainingSet& data, std::span<const uint32_t> samples,
                                        generator::Rng& rng) const {
  return encode_gaussian_mixture(fit_mixture(data, samples), dims_);
}

Eigen::VectorXd sample_mixture(std::span<const GaussianComponent* const> mixture, double total_weight,
                               generator::Rng& rng) {
  double pick = rng.uniform01() * total_weight;
  const GaussianComponent* c = mixture.back();
  for (const GaussianComponent* m : mixture) {
    if (pick < m->weight) {
      c = m;
      break;
    }
    pick -= m->weight;
  }
  Eigen::VectorXd z(c->mean.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = rng.normal();
  return c->mean + c->chol.triangularView<Eigen::Lower>() * z;
}

}  // namespace handforge::estimator
