#pragma once
// Data-driven kinematic joint refinement (thesis §5.4.3, §5.5, eq. 5.10-5.15, Algorithm 5).
//
// Model (eq. 5.10-5.11): the pose database K (generator/posedb/) grouped by viewpoint, each group
// described by an N-component, axis-aligned Gaussian mixture over the 3-D joint locations. The
// database is viewpoint-invariant (canonical wrist frame), so the groups are one set of N clusters
// (k-means over the 63-D canonical poses) seen from each of the 135 viewpoints (viewpoint.h):
// component c of G_a has the joint means R_a mu_c and the axis-aligned variances
// diag(R_a Sigma_cj R_a^T) of the cluster's per-joint covariances, R_a the rotation at the centre
// of viewpoint a. (The thesis fits each K_a separately; seen through one rotation per viewpoint,
// the groups' clusters are these.)
//
// Refinement of one frame's votes:
//   eq. 5.12  per joint a 2-component Gaussian mixture of its votes: isotropic components at the
//             two densest mean-shift modes (the forest's own estimate is the first), their weights
//             and variances fitted by a few weighted EM steps with the means held;
//   eq. 5.13  a joint is high-confidence when its two means are closer than t_q: it takes the
//             heavier mean; the others are undefined;
//   step 15   the high-confidence joints are matched to every component of G_a (a = the forest's
//             viewpoint) by the best similarity transform T; the smallest residual is the nearest
//             neighbour mu_nn. High-confidence joints that are kinematically impossible (a bone to
//             the parent joint `bone_tolerance` longer or shorter than mu_nn's, or further than
//             `reject_sigma` standard deviations from mu_nn) are dropped, the match is redone
//             without them, and each is rebuilt from its parent joint with mu_nn's bone (the
//             detection is discarded; the thesis says only that such hypotheses are "discarded
//             or corrected");
//   eq. 5.14  a low-confidence joint takes the vote component whose mean is closer to mu_nn[j];
//   eq. 5.15  and merges it with mu_nn[j] as the product of the two Gaussians (in the model frame,
//             then mapped back by T).
#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "estimator/estimator.h"
#include "estimator/forest/mean_shift.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/model_file/binary_writer.h"
#include "generator/posedb/pose_database.h"

namespace handforge::estimator {

struct RefinementOptions {
  int components = 32;                 // N of eq. 5.11
  int kmeans_iterations = 20;
  double confident_distance_m = 0.02;  // t_q of eq. 5.13
  double reject_sigma = 3.0;           // impossible: further than this many standard deviations from mu_nn
  double bone_tolerance = 0.3;         // impossible: a bone this fraction longer or shorter than mu_nn's
  double min_sigma_m = 0.004;          // floor of the model's per-axis standard deviation
  void validate() const;               // throws Error naming the field
  bool operator==(const RefinementOptions&) const = default;
};

struct JointGaussian {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d variance = Eigen::Vector3d::Ones();  // m^2 per axis
};

// Eq. 5.12: two Gaussians over one joint's votes; weight 0 marks an absent component.
struct VoteMixture {
  std::array<Eigen::Vector3d, 2> mean{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 2> variance{1e-4, 1e-4};  // isotropic, m^2
  std::array<double, 2> weight{0.0, 0.0};
  bool empty() const { return !(weight[0] > 0); }
};
// `seeds`: the mean shift that finds the two starting means (its bandwidth is their first spread).
VoteMixture fit_vote_mixture(const std::vector<WeightedPoint>& votes, const MeanShiftOptions& seeds);

class KinematicModel {
 public:
  // k-means over the database's canonical poses; deterministic.
  static KinematicModel fit(const generator::PoseDatabase& database, const RefinementOptions& options);
  int components() const { return static_cast<int>(clusters_.size()); }
  // Component c of G_viewpoint: 21 axis-aligned Gaussians, camera axes, wrist at the origin.
  std::array<JointGaussian, render::kJointCount> component(int viewpoint, int c) const;
  const RefinementOptions& options() const { return options_; }

  // Eq. 5.13-5.15 for one frame. Joints without votes count as low-confidence; with fewer than 3
  // high-confidence joints there is nothing to match: every joint keeps its heavier mean, and a
  // joint without votes its `fallback`.
  JointEstimate refine(int viewpoint, const std::array<VoteMixture, render::kJointCount>& votes,
                       const std::array<Eigen::Vector3d, render::kJointCount>& fallback) const;

  void write(BinaryWriter& w) const;
  static KinematicModel read(BinaryReader& r);

 private:
  struct Cluster {
    std::array<Eigen::Vector3d, render::kJointCount> mean;
    std::array<Eigen::Matrix3d, render::kJointCount> covariance;
  };
  RefinementOptions options_;
  std::vector<Cluster> clusters_;
};

}  // namespace handforge::estimator
