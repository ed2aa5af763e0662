#include "estimator/rotation/rotation_clusters.h"

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "core/error.h"

namespace handforge::estimator {

namespace {

// Lloyd iterations at most; k-means on a few thousand rotations settles in far fewer.
constexpr int kMaxIterations = 100;

Eigen::Quaterniond canonical_sign(const Eigen::Quaterniond& q) {
  const Eigen::Vector4d c(q.w(), q.x(), q.y(), q.z());
  for (int i = 0; i < 4; ++i)
    if (c[i] != 0) return c[i] > 0 ? q : Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z());
  return q;
}

// Farthest-point seeding: the first rotation, then each time the rotation farthest from every
// centre so far (the first of equals), which spreads the k centres over the rotations present.
std::vector<Eigen::Quaterniond> farthest_points(const std::vector<Eigen::Quaterniond>& rotations, int k) {
  std::vector<Eigen::Quaterniond> centres{rotations.front()};
  std::vector<double> nearest(rotations.size());
  for (size_t i = 0; i < rotations.size(); ++i) nearest[i] = rotation_distance(rotations[i], centres.back());
  while (static_cast<int>(centres.size()) < k) {
    size_t far = 0;
    for (size_t i = 1; i < rotations.size(); ++i)
      if (nearest[i] > nearest[far]) far = i;
    centres.push_back(rotations[far]);
    for (size_t i = 0; i < rotations.size(); ++i) nearest[i] = std::min(nearest[i], rotation_distance(rotations[i], centres.back()));
  }
  return centres;
}

// The sign-free mean of the members of each cluster (principal eigenvector of sum q q^T); an empty
// cluster keeps its centre.
std::vector<Eigen::Quaterniond> cluster_means(const std::vector<Eigen::Quaterniond>& rotations,
                                              const std::vector<int>& cluster, std::vector<Eigen::Quaterniond> centres) {
  std::vector<Eigen::Matrix4d> scatter(centres.size(), Eigen::Matrix4d::Zero());
  std::vector<int> members(centres.size(), 0);
  for (size_t i = 0; i < rotations.size(); ++i) {
    const Eigen::Vector4d q(rotations[i].w(), rotations[i].x(), rotations[i].y(), rotations[i].z());
    scatter[cluster[i]] += q * q.transpose();
    ++members[cluster[i]];
  }
  for (size_t c = 0; c < centres.size(); ++c) {
    if (members[c] == 0) continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(scatter[c]);
    const Eigen::Vector4d v = eig.eigenvectors().col(3);  // eigenvalues ascend
    centres[c] = canonical_sign(Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized());
  }
  return centres;
}

}  // namespace

double rotation_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return 1.0 - std::abs(a.dot(b));
}

RotationClusters::RotationClusters(std::vector<Eigen::Quaterniond> centres) : centres_(std::move(centres)) {
  if (centres_.empty() || static_cast<int>(centres_.size()) > kMaxClusters)
    throw Error("rotation clusters " + std::to_string(centres_.size()) + ", expected 1.." + std::to_string(kMaxClusters));
  for (size_t c = 0; c < centres_.size(); ++c)
    if (!centres_[c].coeffs().allFinite() || std::abs(centres_[c].norm() - 1.0) > 1e-6)
      throw Error("rotation cluster " + std::to_string(c) + "'s centre is not a finite unit quaternion (norm " +
                  std::to_string(centres_[c].norm()) + ")");
}

RotationClusters RotationClusters::fit(const std::vector<Eigen::Quaterniond>& rotations, int k) {
  if (k < 1 || k > kMaxClusters)
    throw Error("--rotation-clusters " + std::to_string(k) + ", expected 1.." + std::to_string(kMaxClusters));
  if (rotations.size() < static_cast<size_t>(k))
    throw Error("--rotation-clusters " + std::to_string(k) + " for " + std::to_string(rotations.size()) +
                " training frames, expected at most one cluster per frame");
  std::vector<Eigen::Quaterniond> unit(rotations.size());
  for (size_t i = 0; i < rotations.size(); ++i) unit[i] = canonical_sign(rotations[i].normalized());
  RotationClusters clusters(farthest_points(unit, k));
  std::vector<int> cluster(unit.size(), -1);
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    bool moved = false;
    for (size_t i = 0; i < unit.size(); ++i) {
      const int c = clusters.assign(unit[i]);
      moved |= c != cluster[i];
      cluster[i] = c;
    }
    if (!moved) break;
    clusters.centres_ = cluster_means(unit, cluster, clusters.centres_);
  }
  return clusters;
}

int RotationClusters::assign(const Eigen::Quaterniond& q) const {
  int best = 0;
  double best_distance = rotation_distance(q, centres_[0]);
  for (int c = 1; c < size(); ++c) {
    const double d = rotation_distance(q, centres_[c]);
    if (d < best_distance) best = c, best_distance = d;
  }
  return best;
}

}  // namespace handforge::estimator
