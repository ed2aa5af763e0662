// The HSF leaf (thesis Algorithm 10, §7.6.5): samples drawn from a known two-component mixture,
// separated by their 3-D offsets, give back its weights, means and covariances; clusters are found
// in the offsets of all children; quaternions of both signs fit one component; drawing from a
// mixture reproduces it.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "estimator/hsf/partial_pose_leaf.h"

namespace handforge::estimator {
namespace {

struct LeafData {
  TrainingSet set;
  std::vector<float> params;
  std::vector<uint32_t> samples;
};

// n samples with one target point; sample s's offset is offsets[s], its partial pose params[s].
LeafData leaf_data(const std::vector<Eigen::Vector3f>& offsets, const std::vector<Eigen::VectorXd>& params) {
  LeafData d;
  d.set.target_points = 1;
  for (size_t s = 0; s < offsets.size(); ++s) {
    d.set.images.emplace_back();
    d.set.samples.push_back({static_cast<uint32_t>(s), FeaturePoint{}});
    for (int k = 0; k < 3; ++k) d.set.image_points.push_back(offsets[s][k]);
    for (int k = 0; k < 3; ++k) d.set.sample_xyz.push_back(0.0f);
    for (Eigen::Index k = 0; k < params[s].size(); ++k) d.params.push_back(static_cast<float>(params[s][k]));
    d.samples.push_back(static_cast<uint32_t>(s));
  }
  return d;
}

Eigen::VectorXd draw(generator::Rng& rng, const Eigen::Vector2d& mean, const Eigen::Matrix2d& cov) {
  const Eigen::Matrix2d l = Eigen::LLT<Eigen::Matrix2d>(cov).matrixL();
  return mean + l * Eigen::Vector2d(rng.normal(), rng.normal());
}

TEST(HsfLeaf, RecoversATwoComponentMixtureFromItsSamples) {
  const Eigen::Vector2d mean_a(0.2, -0.1), mean_b(1.0, 0.5);
  Eigen::Matrix2d cov_a, cov_b;
  cov_a << 0.010, 0.0, 0.0, 0.004;
  cov_b << 0.040, 0.010, 0.010, 0.020;
  generator::Rng rng(7);
  std::vector<Eigen::Vector3f> offsets;
  std::vector<Eigen::VectorXd> params;
  for (int s = 0; s < 4000; ++s) {
    const bool a = rng.uniform01() < 0.3;
    // The clusters' offsets lie 50 mm apart (bandwidth 10 mm), each spread by 2 mm.
    const Eigen::Vector3f centre = a ? Eigen::Vector3f(0.0f, 0.0f, 0.05f) : Eigen::Vector3f(0.05f, 0.0f, 0.05f);
    offsets.push_back(centre + 0.002f * Eigen::Vector3f(rng.normal(), rng.normal(), rng.normal()));
    params.push_back(a ? draw(rng, mean_a, cov_a) : draw(rng, mean_b, cov_b));
  }
  const LeafData d = leaf_data(offsets, params);
  const double min_std = 0.01;
  const PartialPoseLeaf leaf(d.params, 2, false, min_std, {});
  std::vector<GaussianComponent> m = leaf.fit_mixture(d.set, d.samples);
  ASSERT_EQ(m.size(), 2u);
  if (m[0].weight > m[1].weight) std::swap(m[0], m[1]);
  EXPECT_NEAR(m[0].weight, 0.3, 0.03);
  EXPECT_NEAR(m[1].weight + m[0].weight, 1.0, 1e-9);
  EXPECT_LT((m[0].mean - mean_a).norm(), 0.02);
  EXPECT_LT((m[1].mean - mean_b).norm(), 0.02);
  const Eigen::Matrix2d fit_a = m[0].chol * m[0].chol.transpose(), fit_b = m[1].chol * m[1].chol.transpose();
  const Eigen::Matrix2d reg = min_std * min_std * Eigen::Matrix2d::Identity();
  EXPECT_LT((fit_a - cov_a - reg).norm(), 0.15 * cov_a.norm()) << fit_a;
  EXPECT_LT((fit_b - cov_b - reg).norm(), 0.15 * cov_b.norm()) << fit_b;

  // The payload is the gaussian_mixture_leaf.h layout.
  generator::Rng leaf_rng(1);
  const std::vector<GaussianComponent> decoded = decode_gaussian_mixture(leaf.fit(d.set, d.samples, leaf_rng));
  ASSERT_EQ(decoded.size(), 2u);
  EXPECT_NEAR(decoded[0].weight + decoded[1].weight, 1.0, 1e-6);
}

// Two children whose offsets swap between the clusters: their mean is the same in both (as the
// five finger roots' mean hardly moves when the palm turns), so only clustering the whole offset
// vector j_l (Algorithm 10) tells the clusters, and their partial poses, apart.
TEST(HsfLeaf, ClustersTheOffsetsOfAllChildrenNotTheirMean) {
  generator::Rng rng(3);
  LeafData d;
  d.set.target_points = 2;
  for (uint32_t s = 0; s < 200; ++s) {
    const bool a = s % 2 == 0;
    const Eigen::Vector3f c(a ? 0.03f : -0.03f, 0.0f, 0.0f);
    const Eigen::Vector3f jitter = 0.001f * Eigen::Vector3f(rng.normal(), rng.normal(), rng.normal());
    d.set.images.emplace_back();
    d.set.samples.push_back({s, FeaturePoint{}});
    for (const Eigen::Vector3f& y : {Eigen::Vector3f(c + jitter), Eigen::Vector3f(-c - jitter)})
      for (int k = 0; k < 3; ++k) d.set.image_points.push_back(y[k]);
    for (int k = 0; k < 3; ++k) d.set.sample_xyz.push_back(0.0f);
    d.params.push_back(a ? 0.5f : -0.5f);
    d.samples.push_back(s);
  }
  const PartialPoseLeaf leaf(d.params, 1, false, 0.01, {});
  std::vector<GaussianComponent> m = leaf.fit_mixture(d.set, d.samples);
  ASSERT_EQ(m.size(), 2u);
  if (m[0].mean[0] > m[1].mean[0]) std::swap(m[0], m[1]);
  EXPECT_NEAR(m[0].mean[0], -0.5, 1e-6);
  EXPECT_NEAR(m[1].mean[0], 0.5, 1e-6);
  EXPECT_NEAR(m[0].weight, 0.5, 1e-6);
}

TEST(HsfLeaf, AlignsQuaternionSignsWithinACluster) {
  const Eigen::Vector4d q = Eigen::Vector4d(0.9, 0.3, -0.2, 0.25).normalized();
  generator::Rng rng(3);
  std::vector<Eigen::Vector3f> offsets;
  std::vector<Eigen::VectorXd> params;
  for (int s = 0; s < 200; ++s) {
    Eigen::Vector4d p = (q + 0.01 * Eigen::Vector4d(rng.normal(), rng.normal(), rng.normal(), rng.normal())).normalized();
    params.push_back(s % 2 ? Eigen::VectorXd(-p) : Eigen::VectorXd(p));  // q and -q: one rotation
    offsets.push_back(Eigen::Vector3f(0.0f, 0.06f, 0.0f));
  }
  const LeafData d = leaf_data(offsets, params);
  const PartialPoseLeaf leaf(d.params, 4, true, 0.004, {});
  const std::vector<GaussianComponent> m = leaf.fit_mixture(d.set, d.samples);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_GT(std::abs(m[0].mean.dot(q)), 0.99);  // averaging q with -q unaligned would give ~0
}

TEST(HsfLeaf, SamplingReproducesTheMixture) {
  GaussianComponent a{0.25, Eigen::Vector2d(-1.0, 0.0), Eigen::Matrix2d::Identity() * 0.1};
  GaussianComponent b{0.75, Eigen::Vector2d(2.0, 1.0), Eigen::Matrix2d::Identity() * 0.2};
  const std::vector<const GaussianComponent*> mixture = {&a, &b};
  generator::Rng rng(5);
  int near_a = 0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd x = sample_mixture(mixture, 1.0, rng);
    near_a += (x - a.mean).norm() < (x - b.mean).norm();
    sum += x;
  }
  EXPECT_NEAR(near_a / double(n), 0.25, 0.015);
  EXPECT_LT((sum / n - (0.25 * a.mean + 0.75 * b.mean)).norm(), 0.03);
}

}  // namespace
}  // namespace handforge::estimator
