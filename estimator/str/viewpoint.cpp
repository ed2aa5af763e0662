#include "estimator/str/viewpoint.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "core/error.h"

namespace handforge::estimator {

namespace {

constexpr double kViewPi = std::numbers::pi;

int step_of(double angle, double lo, double hi, int steps) {
  const int s = static_cast<int>(std::floor((angle - lo) / (hi - lo) * steps));
  return std::clamp(s, 0, steps - 1);
}

double centre_of(int step, double lo, double hi, int steps) { return lo + (step + 0.5) * (hi - lo) / steps; }

}  // namespace

int viewpoint_of_rotation(const Eigen::Matrix3d& R) {
  // R = Rz(roll) Rx(pitch) Ry(yaw): its third row is (-cos p sin y, sin p, cos p cos y) and its
  // second column's first two entries (-sin r cos p, cos r cos p).
  const double pitch = std::asin(std::clamp(R(2, 1), -1.0, 1.0));
  const double yaw = std::atan2(-R(2, 0), R(2, 2));
  const double roll = std::atan2(-R(0, 1), R(1, 1));
  const int r = step_of(roll, -kViewPi, kViewPi, kRollSteps);
  const int p = step_of(pitch, -kViewPi / 2, kViewPi / 2, kPitchSteps);
  const int y = step_of(yaw, -kViewPi, kViewPi, kYawSteps);
  return (r * kPitchSteps + p) * kYawSteps + y;
}

int viewpoint_of_joints(const generator::JointArray& joints) {
  return viewpoint_of_rotation(generator::canonical_transform(joints).rotation().transpose());
}

Eigen::Matrix3d viewpoint_rotation(int label) {
  if (label < 0 || label >= kViewpoints)
    throw Error("viewpoint label " + std::to_string(label) + ", expected 0.." + std::to_string(kViewpoints - 1));
  const int y = label % kYawSteps, p = (label / kYawSteps) % kPitchSteps, r = label / (kYawSteps * kPitchSteps);
  const double roll = centre_of(r, -kViewPi, kViewPi, kRollSteps);
  const double pitch = centre_of(p, -kViewPi / 2, kViewPi / 2, kPitchSteps);
  const double yaw = centre_of(y, -kViewPi, kViewPi, kYawSteps);
  return (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

}  // namespace handforge::estimator
