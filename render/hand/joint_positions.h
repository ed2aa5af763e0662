#pragma once
// 21 joint positions that start at zero, for records whose joints are filled later. An array of
// Eigen vectors written `std::array<Eigen::Vector3d, N> x{}` is not zeroed: Eigen's default
// constructor leaves a vector's coefficients unset, so a record read before every joint is
// written would carry whatever the memory held.
#include <Eigen/Core>
#include <array>

#include "render/hand/skeleton.h"

namespace handforge::render {

inline std::array<Eigen::Vector3d, kJointCount> zero_joints() {
  std::array<Eigen::Vector3d, kJointCount> joints;
  joints.fill(Eigen::Vector3d::Zero());
  return joints;
}

}  // namespace handforge::render
