#pragma once
// The leaf-model interface of the hierarchical sampling forests (thesis §7.6.4-7.6.5, Algorithm
// 10): a leaf stores a Gaussian mixture over the partial-pose parameters q_l of its samples, one
// component per mean-shift cluster of their 3-D offsets (the offsets are only a proxy that makes
// clusters compact in angle space; bandwidth 0.01 m in the thesis). At test time HSO draws M
// samples from the mixture and ranks them with the silver energy.
//
// This file fixes the payload layout and its reader/writer so that the HSF leaf model (a
// LeafModel whose fit() runs Algorithm 10 on the samples' pose parameters) and the HSO sampler
// plug into the forest core without a new node or file type (the fit: estimator/hsf/).
//
// Payload (floats): K (component count), D (parameter dimension), then per component: weight,
// mean (D), the lower-triangular Cholesky factor L of its covariance, row-major (D (D + 1) / 2),
// so sampling is mean + L z with z ~ N(0, I).
#include <Eigen/Core>
#include <span>
#include <vector>

#include "core/error.h"

namespace handforge::estimator {

struct GaussianComponent {
  double weight = 0;        // >= 0; the weights of a mixture sum to 1
  Eigen::VectorXd mean;     // D
  Eigen::MatrixXd chol;     // D x D lower triangular, covariance = chol chol^T
};

inline std::vector<float> encode_gaussian_mixture(const std::vector<GaussianComponent>& mixture, int dims) {
  std::vector<float> p{static_cast<float>(mixture.size()), static_cast<float>(dims)};
  for (const GaussianComponent& c : mixture) {
    p.push_back(static_cast<float>(c.weight));
    for (int i = 0; i < dims; ++i) p.push_back(static_cast<float>(c.mean[i]));
    for (int i = 0; i < dims; ++i)
      for (int j = 0; j <= i; ++j) p.push_back(static_cast<float>(c.chol(i, j)));
  }
  return p;
}

// Throws Error when the payload's sizes disagree with its header.
inline std::vector<GaussianComponent> decode_gaussian_mixture(std::span<const float> p) {
  if (p.size() < 2) throw Error("gaussian mixture leaf: payload of " + std::to_string(p.size()) + " floats");
  const int k = static_cast<int>(p[0]), d = static_cast<int>(p[1]);
  const size_t per = 1 + static_cast<size_t>(d) + static_cast<size_t>(d) * (d + 1) / 2;
  if (k < 0 || d < 1 || p.size() != 2 + per * k)
    throw Error("gaussian mixture leaf: " + std::to_string(k) + " components of dimension " + std::to_string(d) +
                " do not fill " + std::to_string(p.size()) + " floats");
  std::vector<GaussianComponent> out(k);
  size_t at = 2;
  for (GaussianComponent& c : out) {
    c.weight = p[at++];
    c.mean.resize(d);
    for (int i = 0; i < d; ++i) c.mean[i] = p[at++];
    c.chol = Eigen::MatrixXd::Zero(d, d);
    for (int i = 0; i < d; ++i)
      for (int j = 0; j <= i; ++j) c.chol(i, j) = p[at++];
  }
  return out;
}

}  // namespace handforge::estimator
