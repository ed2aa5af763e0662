// Mean shift finds known modes; reservoir sampling is uniform.
#include <gtest/gtest.h>

#include "estimator/forest/mean_shift.h"
#include "estimator/forest/reservoir.h"

namespace handforge::estimator {
namespace {

TEST(MeanShift, FindsKnownModesInDensityOrder) {
  generator::Rng rng(3);
  std::vector<WeightedPoint> pts;
  const Eigen::Vector3f a(0.1f, 0.0f, 0.5f), b(-0.05f, 0.08f, 0.45f);
  for (int i = 0; i < 300; ++i)  // 300 around a, 120 around b, 40 uniform outliers
    pts.push_back({a + 0.004f * Eigen::Vector3f(rng.normal(), rng.normal(), rng.normal()), 1.0f});
  for (int i = 0; i < 120; ++i)
    pts.push_back({b + 0.004f * Eigen::Vector3f(rng.normal(), rng.normal(), rng.normal()), 1.0f});
  for (int i = 0; i < 40; ++i)
    pts.push_back({Eigen::Vector3f(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(0.2, 0.8)), 1.0f});
  MeanShiftOptions o;
  o.bandwidth_m = 0.015f;
  o.max_seeds = 64;
  o.max_modes = 2;
  const auto modes = mean_shift_modes(pts, o);
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_LT((modes[0].xyz - a).norm(), 0.002f);
  EXPECT_LT((modes[1].xyz - b).norm(), 0.002f);
  EXPECT_GT(modes[0].density, modes[1].density);
  EXPECT_NEAR(modes[0].support, 300.0 / 460, 0.05);
}

TEST(MeanShift, WeightsDecideTheDensestMode) {
  std::vector<WeightedPoint> pts = {{Eigen::Vector3f(0, 0, 0), 1.0f}, {Eigen::Vector3f(1, 0, 0), 5.0f}};
  MeanShiftOptions o;
  o.bandwidth_m = 0.05f;
  const auto modes = mean_shift_modes(pts, o);
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_NEAR(modes[0].xyz.x(), 1.0f, 1e-5f);
}

TEST(MeanShift, EmptyInputHasNoMode) { EXPECT_TRUE(mean_shift_modes({}, MeanShiftOptions()).empty()); }

TEST(Reservoir, KeepsKAndIsUniform) {
  // Each of 10 items should be kept in ~k/n = 30% of 20000 runs.
  std::vector<int> hits(10, 0);
  generator::Rng rng(9);
  for (int run = 0; run < 20000; ++run) {
    Reservoir<int> r(3, rng);
    for (int i = 0; i < 10; ++i) r.add(i);
    ASSERT_EQ(r.items().size(), 3u);
    for (int x : r.items()) ++hits[x];
  }
  for (int h : hits) EXPECT_NEAR(h / 20000.0, 0.3, 0.02);
}

}  // namespace
}  // namespace handforge::estimator

#include "estimator/forest/gaussian_mixture_leaf.h"

namespace handforge::estimator {
namespace {

TEST(GaussianMixtureLeaf, PayloadRoundTripsAndSizesAreChecked) {
  GaussianComponent a{0.75, Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Matrix3d::Identity() * 0.05};
  GaussianComponent b{0.25, Eigen::Vector3d(1, 2, 3), Eigen::Matrix3d::Zero()};
  b.chol(2, 0) = 0.5f;
  const std::vector<float> p = encode_gaussian_mixture({a, b}, 3);
  EXPECT_EQ(p.size(), 2u + 2 * (1 + 3 + 6));
  const auto back = decode_gaussian_mixture(p);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_FLOAT_EQ(back[0].weight, 0.75);
  EXPECT_TRUE(back[1].mean.isApprox(b.mean));
  EXPECT_FLOAT_EQ(back[1].chol(2, 0), 0.5f);
  EXPECT_FLOAT_EQ(back[1].chol(0, 2), 0.0f);  // upper triangle is not stored
  EXPECT_THROW(decode_gaussian_mixture(std::span<const float>(p).first(p.size() - 1)), Error);
}

}  // namespace
}  // namespace handforge::estimator
