#pragma once
// The flat search space of the pose fitters (PSO and Levenberg-Marquardt): a pose as
//   [0, 3)   translation of the wrist, m (camera frame)
//   [3, 6)   rotation vector omega, rad: rotation = exp(omega) * base_rotation (camera frame)
//   [6, 6+A) articulation angles, rad, in render::Angle order (A = 20, or 21 with the extra thumb DoF)
// A rotation vector about a base keeps the space Euclidean near the seeds, where quaternion
// components would need renormalisation (the particles of FORTH's PSO).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "render/hand/joint_limits.h"
#include "render/hand/pose.h"

namespace handforge::annotator {

class PoseVector {
 public:
  PoseVector(const Eigen::Quaterniond& base_rotation, bool extra_thumb_dof)
      : base_(base_rotation.normalized()), extra_(extra_thumb_dof) {}

  int angles() const { return extra_ ? render::kAngleCount : render::kCoreAngleCount; }
  int dimension() const { return 6 + angles(); }
  const Eigen::Quaterniond& base_rotation() const { return base_; }

  Eigen::VectorXd to_vector(const render::HandPose& pose) const;
  // The pose of x; angles as given (possibly beyond the limits).
  render::HandPose to_pose(const Eigen::VectorXd& x) const;

  // Angle limits in radians, widened by `slack_rad` on both sides (dimension() entries; the global
  // part gets translation +- translation_m and rotation +- rotation_rad around `centre`).
  void box(const Eigen::VectorXd& centre, double translation_m, double rotation_rad, double slack_rad,
           Eigen::VectorXd& lower, Eigen::VectorXd& upper) const;

 private:
  Eigen::Quaterniond base_;
  bool extra_;
};

// Sum over the angles of how far each lies beyond its limits, deg (0 within the limits).
double limit_excess_deg(const render::HandPose& pose, bool extra_thumb_dof);

}  // namespace handforge::annotator
