#pragma once
// The canonical wrist frame of the pose database (thesis §4.1.1 step 1: the database is
// "viewpoint-invariant (only 20 DoF)"): joints are expressed relative to the hand itself, so one
// database entry stands for every view of the pose.
//
// Frame of a right hand, from its rigid palm joints: origin at the wrist; -y along wrist -> middle
// MCP; z the palm normal pointing to the back of the hand (the palm faces -z), i.e. the normal of
// the plane through wrist, index MCP and little MCP, made orthogonal to y; x = y cross z (towards
// the thumb). This is the model frame of render/hand/kinematics.h for an unrotated hand.
// A left hand is mirrored (x -> -x) first, so both sides share one canonical frame.
#include <Eigen/Geometry>
#include <array>

#include "render/hand/shape.h"
#include "render/hand/skeleton.h"

namespace handforge::generator {

using JointArray = std::array<Eigen::Vector3d, render::kJointCount>;  // 21 joints, m

// The rigid transform (det +1) camera/model frame -> canonical frame of a RIGHT hand's joints (m).
// Throws Error when the palm joints are degenerate (coincident or colinear).
Eigen::Isometry3d canonical_transform(const JointArray& joints);

// `joints` in the canonical frame: for a left hand mirrored (x -> -x) first, then
// canonical_transform of the (mirrored) joints applied.
JointArray to_canonical(const JointArray& joints, render::Side side = render::Side::kRight);

}  // namespace handforge::generator
