#pragma once
// The quantised space of global hand rotations (thesis §7.7.2, after Sharp et al. 2015: "quantize
// the space into 128 clusters, and train an HSF per each"): K unit quaternions, the centres of a
// k-means clustering of the training frames' wrist rotations (render::HandPose::rotation, model to
// camera). q and -q are one rotation, so the distance is 1 - |<q, c>| and a cluster's centre is
// the principal eigenvector of the sum of its members' q q^T, the sign-free mean. Deterministic:
// farthest-point initialisation from the first frame, then Lloyd iterations in frame order.
#include <vector>

#include <Eigen/Geometry>

namespace handforge::estimator {

class RotationClusters {
 public:
  // Throws Error unless there are 1..kMaxClusters finite unit centres.
  explicit RotationClusters(std::vector<Eigen::Quaterniond> centres);

  // k-means of `rotations` into k clusters; throws Error when k is out of 1..kMaxClusters or
  // there are fewer rotations than k.
  static RotationClusters fit(const std::vector<Eigen::Quaterniond>& rotations, int k);

  int size() const { return static_cast<int>(centres_.size()); }
  const std::vector<Eigen::Quaterniond>& centres() const { return centres_; }
  // The cluster of rotation q: the nearest centre, the lowest index of equals.
  int assign(const Eigen::Quaterniond& q) const;

  static constexpr int kMaxClusters = 256;

 private:
  std::vector<Eigen::Quaterniond> centres_;  // sign canonical: first non-zero of (w, x, y, z) > 0
};

// 1 - |<a, b>|: 0 for the same rotation (either sign), 1 for rotations 180 degrees apart.
double rotation_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace handforge::estimator
