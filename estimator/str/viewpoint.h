#pragma once
// Viewpoint labels of the STR forest (thesis §5.4.1): "Viewpoint of a patch is represented by the
// roll, pitch and yaw angles, which are quantised into 3, 5 and 9 steps respectively. The view
// label a in {1 ... 135} indicates one of the 135 quantised viewpoints."
//
// The angles are those of the hand's canonical wrist frame (generator/posedb/canonical_frame.h) in
// the camera: camera_from_canonical = Rz(roll) Rx(pitch) Ry(yaw), so the identity (palm facing the
// camera, fingers up the image) is roll = pitch = yaw = 0. Roll and yaw cover (-180°, 180°], pitch
// [-90°, 90°], each cut into equal steps; label = (roll step * 5 + pitch step) * 9 + yaw step
// (0-based here).
#include <Eigen/Core>

#include "generator/posedb/canonical_frame.h"

namespace handforge::estimator {

inline constexpr int kRollSteps = 3, kPitchSteps = 5, kYawSteps = 9;
inline constexpr int kViewpoints = kRollSteps * kPitchSteps * kYawSteps;  // 135

// The viewpoint label 0..134 of a rotation camera <- canonical hand frame.
int viewpoint_of_rotation(const Eigen::Matrix3d& camera_from_canonical);
// The viewpoint label of a right hand's 21 joints (camera frame); throws Error on degenerate palms.
int viewpoint_of_joints(const generator::JointArray& joints);
// The rotation at the centre of viewpoint `label`'s three angle steps.
Eigen::Matrix3d viewpoint_rotation(int label);

}  // namespace handforge::estimator
