#include "render/raycast/hand_placement.h"

#include <cmath>
#include <numbers>

#include "core/error.h"

namespace handforge::render {

Eigen::Vector3d palm_centre(const PosedSkeleton& posed) {
  Eigen::Vector3d sum = posed.joints[kWrist];
  for (int j : {kIndexMcp, kMiddleMcp, kRingMcp, kLittleMcp}) sum += posed.joints[j];
  return sum / 5.0;
}

Eigen::Quaterniond view_rotation(const Eigen::Vector3d& rpy_deg) {
  const Eigen::Vector3d r = rpy_deg * (std::numbers::pi / 180.0);
  const Eigen::Quaterniond q = Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitX());
  return q.normalized();
}

HandPose place_hand(const HandPose& pose, const RestSkeleton& skeleton,
                    const Eigen::Vector3d& roll_pitch_yaw_deg, std::optional<double> distance_m) {
  if (!roll_pitch_yaw_deg.allFinite())
    throw Error("view: roll, pitch, yaw must be finite degrees");
  if (distance_m && !(std::isfinite(*distance_m) && *distance_m > 0.0))
    throw Error("distance: " + std::to_string(*distance_m) + " m, expected > 0");
  // Palm centre in the model frame (identity global transform).
  HandPose local = pose;
  local.translation.setZero();
  local.rotation.setIdentity();
  const Eigen::Vector3d c_model = palm_centre(forward_kinematics(skeleton, local));
  const Eigen::Quaterniond r0 = pose.rotation.normalized();
  const Eigen::Vector3d c_camera = r0 * c_model + pose.translation;

  HandPose out = pose;
  out.rotation = (view_rotation(roll_pitch_yaw_deg) * r0).normalized();
  const Eigen::Vector3d target = distance_m ? Eigen::Vector3d(0.0, 0.0, *distance_m) : c_camera;
  // Solve R c_model + t = target for t.
  out.translation = target - out.rotation * c_model;
  return out;
}

}  // namespace handforge::render
