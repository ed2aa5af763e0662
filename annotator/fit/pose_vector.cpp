#include "annotator/fit/pose_vector.h"
#include "core/units.h"

#include <numbers>

namespace handforge::annotator {
namespace {
}

Eigen::VectorXd PoseVector::to_vector(const render::HandPose& pose) const {
  Eigen::VectorXd x(dimension());
  x.head<3>() = pose.translation;
  const Eigen::AngleAxisd delta(pose.rotation.normalized() * base_.conjugate());
  x.segment<3>(3) = delta.angle() * delta.axis();
  for (int a = 0; a < angles(); ++a) x(6 + a) = pose.angles[a];
  return x;
}

render::HandPose PoseVector::to_pose(const Eigen::VectorXd& x) const {
  render::HandPose pose;
  pose.translation = x.head<3>();
  const Eigen::Vector3d omega = x.segment<3>(3);
  const double angle = omega.norm();
  const Eigen::Quaterniond delta =
      angle > 1e-12 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega / angle)) : Eigen::Quaterniond::Identity();
  pose.rotation = (delta * base_).normalized();
  for (int a = 0; a < angles(); ++a) pose.angles[a] = x(6 + a);
  return pose;
}

void PoseVector::box(const Eigen::VectorXd& centre, double translation_m, double rotation_rad, double slack_rad,
                     Eigen::VectorXd& lower, Eigen::VectorXd& upper) const {
  lower.resize(dimension());
  upper.resize(dimension());
  for (int k = 0; k < 3; ++k) {
    lower(k) = centre(k) - translation_m, upper(k) = centre(k) + translation_m;
    lower(3 + k) = centre(3 + k) - rotation_rad, upper(3 + k) = centre(3 + k) + rotation_rad;
  }
  for (int a = 0; a < angles(); ++a) {
    const render::AngleLimit& l = render::angle_limit(a);
    lower(6 + a) = l.min_deg * kDeg - slack_rad;
    upper(6 + a) = l.max_deg * kDeg + slack_rad;
  }
}

double limit_excess_deg(const render::HandPose& pose, bool extra_thumb_dof) {
  double excess = 0.0;
  const int n = extra_thumb_dof ? render::kAngleCount : render::kCoreAngleCount;
  for (int a = 0; a < n; ++a) {
    const render::AngleLimit& l = render::angle_limit(a);
    const double deg = pose.angles[a] / kDeg;
    excess += std::max({0.0, l.min_deg - deg, deg - l.max_deg});
  }
  if (!extra_thumb_dof) excess += std::abs(pose.angles[render::kThumbMcpAbd]) / kDeg;
  return excess;
}

}  // namespace handforge::annotator
