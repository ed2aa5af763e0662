// Rotation clusters (k-means on unit quaternions, q ~ -q) and the share of HSO's hypotheses each
// cluster gets from the rotation classifier's posterior (thesis §7.7.2).
#include <gtest/gtest.h>

#include <numeric>

#include <Eigen/Geometry>

#include "core/error.h"
#include "estimator/rotation/hypothesis_allocation.h"
#include "estimator/rotation/rotation_clusters.h"
#include "generator/sampling/random.h"
#include "tests/support/error_of.h"

namespace handforge::estimator {
namespace {

using handforge::testing::error_of;

// Rotations within `spread_rad` of `centre` (a random axis each), either sign.
std::vector<Eigen::Quaterniond> around(const Eigen::Quaterniond& centre, double spread_rad, int n, uint64_t seed) {
  generator::Rng rng(seed);
  std::vector<Eigen::Quaterniond> out;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d axis = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    Eigen::Quaterniond q = centre * Eigen::Quaterniond(Eigen::AngleAxisd(rng.uniform(0, spread_rad), axis));
    if (i % 2) q.coeffs() = -q.coeffs();  // the same rotation
    out.push_back(q);
  }
  return out;
}

TEST(RotationClusters, RecoversSeparatedGroupsWhateverTheQuaternionSign) {
  const std::vector<Eigen::Quaterniond> centres = {
      Eigen::Quaterniond::Identity(), Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX())),
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()))};
  std::vector<Eigen::Quaterniond> all;
  for (size_t g = 0; g < centres.size(); ++g)
    for (const auto& q : around(centres[g], 0.2, 40, 7 + g)) all.push_back(q);
  const RotationClusters c = RotationClusters::fit(all, 3);
  ASSERT_EQ(c.size(), 3);
  for (size_t g = 0; g < centres.size(); ++g) {
    const int cluster = c.assign(centres[g]);
    EXPECT_LT(rotation_distance(c.centres()[cluster], centres[g]), 1e-3) << g;  // the group's mean
    for (int i = 0; i < 40; ++i) EXPECT_EQ(c.assign(all[g * 40 + i]), cluster) << g << " " << i;
  }
  EXPECT_EQ(c.assign(Eigen::Quaterniond(-1, 0, 0, 0)), c.assign(Eigen::Quaterniond::Identity()));
}

TEST(RotationClusters, AreAFunctionOfTheRotationsAlone) {
  const std::vector<Eigen::Quaterniond> r = around(Eigen::Quaterniond::Identity(), M_PI, 300, 3);
  const RotationClusters a = RotationClusters::fit(r, 8), b = RotationClusters::fit(r, 8);
  for (int c = 0; c < 8; ++c) EXPECT_EQ(a.centres()[c].coeffs(), b.centres()[c].coeffs());
  // Every rotation sits in the cluster of its nearest centre, and every cluster has members.
  std::vector<int> members(8, 0);
  for (const auto& q : r) ++members[a.assign(q)];
  for (int c = 0; c < 8; ++c) EXPECT_GT(members[c], 0) << c;
}

TEST(RotationClusters, RefuseOutOfRangeCountsWithOneLine) {
  const std::vector<Eigen::Quaterniond> r = around(Eigen::Quaterniond::Identity(), 1.0, 5, 1);
  EXPECT_EQ(error_of([&] { RotationClusters::fit(r, 0); }), "--rotation-clusters 0, expected 1..256");
  EXPECT_EQ(error_of([&] { RotationClusters::fit(r, 257); }), "--rotation-clusters 257, expected 1..256");
  EXPECT_EQ(error_of([&] { RotationClusters::fit(r, 6); }),
            "--rotation-clusters 6 for 5 training frames, expected at most one cluster per frame");
  EXPECT_NE(error_of([&] { RotationClusters({Eigen::Quaterniond(2, 0, 0, 0)}); }).find("not a finite unit quaternion"),
            std::string::npos);
}

TEST(HypothesisAllocation, SharesTheHypothesesByThePosterior) {
  EXPECT_EQ(allocate_hypotheses({0.1, 0.6, 0.3}, 10), (std::vector<int>{1, 6, 3}));
  EXPECT_EQ(allocate_hypotheses({0.1, 0.6, 0.3}, 1), (std::vector<int>{0, 1, 0}));  // the most probable alone
  EXPECT_EQ(allocate_hypotheses({0.5, 0.5}, 3), (std::vector<int>{2, 1}));          // ties to the lower cluster
  EXPECT_EQ(allocate_hypotheses({0.25, 0.25, 0.25, 0.25}, 2), (std::vector<int>{1, 1, 0, 0}));
  const std::vector<int> many = allocate_hypotheses({0.07, 0.11, 0.13, 0.29, 0.4}, 14);
  EXPECT_EQ(std::accumulate(many.begin(), many.end(), 0), 14);
  EXPECT_EQ(many, (std::vector<int>{1, 1, 2, 4, 6}));  // 0.98 1.54 1.82 4.06 5.6: the largest remainders round up
  EXPECT_THROW(allocate_hypotheses({0.0, 0.0}, 3), Error);
}

}  // namespace
}  // namespace handforge::estimator
