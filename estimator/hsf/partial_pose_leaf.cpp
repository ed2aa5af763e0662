#include "estimator/hsf/partial_pose_leaf.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "core/error.h"

namespace handforge::estimator {

namespace {

// The proxy of sample s that Algorithm 10 clusters: j_l, its offsets to all of the node's children
// (3 floats each). Their mean would do for one child, but it hardly moves when the palm turns about
// its centre, which is what the wrist rotation's leaf is to tell apart.
Eigen::VectorXf offsets_of(const TrainingSet& data, uint32_t s) {
  Eigen::VectorXf j(data.target_dims());
  data.target(s, j.data());
  return j;
}

// Weighted Gaussian mean shift from one seed over the offset vectors (mean_shift.h's climb in
// 3 x children dimensions); the kernel sum at the end goes to *density.
Eigen::VectorXf climb_offsets(const std::vector<Eigen::VectorXf>& j, std::span<const float> w, Eigen::VectorXf y,
                              const MeanShiftOptions& o, float& density) {
  const float inv_b2 = 1.0f / (o.bandwidth_m * o.bandwidth_m);
  for (int it = 0; it < o.max_iterations; ++it) {
    Eigen::VectorXf num = Eigen::VectorXf::Zero(y.size());
    density = 0;
    for (size_t i = 0; i < j.size(); ++i) {
      const float k = w[i] * std::exp(-(y - j[i]).squaredNorm() * inv_b2);
      num += k * j[i];
      density += k;
    }
    if (!(density > 0)) break;
    const Eigen::VectorXf next = num / density;
    const float step2 = (next - y).squaredNorm();
    y = next;
    if (step2 < o.tolerance_m * o.tolerance_m) break;
  }
  return y;
}

// Modes of the offsets, densest first, at most max_modes: seeds spread over the samples in order,
// climbs ending within half a bandwidth of a mode merged into it (as mean_shift_modes).
std::vector<Eigen::VectorXf> offset_modes(const std::vector<Eigen::VectorXf>& j, std::span<const float> w,
                                          const MeanShiftOptions& o) {
  std::vector<std::pair<float, Eigen::VectorXf>> found;
  const size_t seeds = std::min<size_t>(j.size(), static_cast<size_t>(std::max(1, o.max_seeds)));
  for (size_t s = 0; s < seeds; ++s) {
    float density = 0;
    Eigen::VectorXf y = climb_offsets(j, w, j[s * j.size() / seeds], o, density);
    const bool merged = std::any_of(found.begin(), found.end(), [&](const auto& m) {
      return (m.second - y).squaredNorm() < 0.25f * o.bandwidth_m * o.bandwidth_m;
    });
    if (!merged && density > 0) found.emplace_back(density, std::move(y));
  }
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  if (static_cast<int>(found.size()) > o.max_modes) found.resize(o.max_modes);
  std::vector<Eigen::VectorXf> modes;
  for (auto& m : found) modes.push_back(std::move(m.second));
  if (modes.empty()) modes.push_back(j.front());
  return modes;
}

// Index of the nearest mode of each offset vector.
std::vector<int> nearest_modes(const std::vector<Eigen::VectorXf>& j, const std::vector<Eigen::VectorXf>& modes) {
  std::vector<int> cluster(j.size(), 0);
  for (size_t i = 0; i < j.size(); ++i) {
    float best = std::numeric_limits<float>::infinity();
    for (size_t m = 0; m < modes.size(); ++m) {
      const float d = (j[i] - modes[m]).squaredNorm();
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
  std::vector<Eigen::VectorXf> offsets(samples.size());
  std::vector<float> weights(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) offsets[i] = offsets_of(data, samples[i]), weights[i] = data.weight(samples[i]);
  const std::vector<Eigen::VectorXf> modes = offset_modes(offsets, weights, options_.mean_shift);
  const std::vector<int> cluster = nearest_modes(offsets, modes);

  const int d = dims_;
  std::vector<GaussianComponent> mixture;
  double total = 0;
  for (float w : weights) total += w;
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
      w += weights[i];
      sum += weights[i] * q;
      outer += weights[i] * q * q.transpose();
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
