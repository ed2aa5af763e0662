#pragma once
// Rest skeleton and forward kinematics (thesis Algorithm 8: wrist -> finger roots -> mid -> tips).
//
// Model frame (right hand): origin at the wrist, fingers along -y, palm facing -z, thumb towards
// +x. It equals the camera frame (x right, y down, z forward) at identity rotation, so an
// identity-rotation hand stands upright with its palm towards the camera. Each joint has a local
// frame whose -y axis points along its bone (to the child), x is the flexion axis and +z points to
// the back of the hand. A left hand is the mirror image x -> -x of the right hand.
#include <Eigen/Geometry>
#include <array>

#include "render/hand/pose.h"
#include "render/hand/shape.h"

namespace handforge::render {

// Pose-independent geometry of one hand, always stored as a right hand (a left hand is mirrored
// at the end of forward kinematics).
struct RestSkeleton {
  std::array<Eigen::Vector3d, kJointCount> offset;         // m, joint origin in its parent's frame
  std::array<Eigen::Matrix3d, kJointCount> rest_rotation;  // joint frame in its parent's frame
  std::array<double, kJointCount> radius;                  // m, flesh radius around each joint
  std::array<Eigen::Vector3d, kBoneCount> bone_scale;      // local x/y/z scale vs. the reference
  Side side = Side::kRight;
};

// The parametric skeleton of a shape (validated first; throws Error when out of range).
RestSkeleton make_rest_skeleton(const HandShape& shape);

// A rest skeleton through given rest joint positions (m, model frame of `side`), e.g. of an
// imported rig; the palm frame comes from the wrist and the index/little MCPs. Bone scales are 1.
RestSkeleton rest_skeleton_from_joints(const std::array<Eigen::Vector3d, kJointCount>& joints,
                                       Side side);

struct PosedSkeleton {
  std::array<Eigen::Vector3d, kJointCount> joints;      // m, camera frame
  std::array<Eigen::Isometry3d, kJointCount> frames;    // rigid joint frames, camera frame
  std::array<Eigen::Affine3d, kBoneCount> bones;        // frames[bone_joint(b)] * bone scale
};

// Forward kinematics: F_j = F_parent * T(offset_j) * R_rest_j * Rz(abduction) * Rx(flexion),
// then the global transform T(translation) * R(rotation). The rotation is normalised.
PosedSkeleton forward_kinematics(const RestSkeleton& skeleton, const HandPose& pose);

// The four joints of one finger (root first), by the same operations as forward_kinematics, so
// equal to its joints[finger_root_joint(finger) + k]: a fifth of its work, for searches that vary
// one finger's angles at a time (HSO's layers 3 and 4, estimator/hsf).
std::array<Eigen::Vector3d, 4> finger_joints(const RestSkeleton& skeleton, const HandPose& pose, int finger);

// Mirror x -> -x in the model frame (right <-> left).
inline const Eigen::Matrix3d& mirror_x() {
  static const Eigen::Matrix3d m = Eigen::Vector3d(-1.0, 1.0, 1.0).asDiagonal();
  return m;
}

}  // namespace handforge::render
