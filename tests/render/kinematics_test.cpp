#include "render/hand/kinematics.h"

#include <gtest/gtest.h>

#include <numbers>

#include "core/error.h"
#include "core/units.h"
#include "render/hand/joint_limits.h"

namespace handforge::render {
namespace {


TEST(Kinematics, ZeroPoseGivesRestJoints) {
  const RestSkeleton s = make_rest_skeleton(HandShape{});
  const PosedSkeleton p = forward_kinematics(s, HandPose{});
  // Rest joints are the accumulated offsets (all rest rotations of the long fingers are rotations
  // about z, so a finger's joints lie on a line from its MCP).
  EXPECT_TRUE(p.joints[kWrist].isZero());
  EXPECT_TRUE(p.joints[kMiddleMcp].isApprox(s.offset[kMiddleMcp]));
  const double middle_length = (p.joints[kMiddleTip] - p.joints[kWrist]).norm();
  EXPECT_NEAR(middle_length, kReferenceHandLength, 1e-3);
  // Fingers point along -y, thumb towards +x, index at +x of little for a right hand.
  EXPECT_LT(p.joints[kMiddleTip].y(), -0.18);
  EXPECT_GT(p.joints[kThumbTip].x(), 0.05);
  EXPECT_GT(p.joints[kIndexMcp].x(), p.joints[kLittleMcp].x());
}

TEST(Kinematics, RotatingOneJointMovesExactlyItsDescendants) {
  const RestSkeleton s = make_rest_skeleton(HandShape{});
  const PosedSkeleton rest = forward_kinematics(s, HandPose{});
  HandPose pose;
  const double angle = 40 * kDeg;
  pose.angles[kIndexPipFlex] = angle;
  const PosedSkeleton bent = forward_kinematics(s, pose);
  for (int j = 0; j < kJointCount; ++j) {
    const bool descendant = j == kIndexDip || j == kIndexTip;
    if (!descendant) {
      EXPECT_TRUE(bent.joints[j].isApprox(rest.joints[j], 1e-12)) << joint_name(j);
      continue;
    }
    // Rotation about the PIP: distance to the PIP is kept and the bone turns by exactly `angle`.
    const Eigen::Vector3d pip = rest.joints[kIndexPip];
    const Eigen::Vector3d a = rest.joints[j] - pip, b = bent.joints[j] - pip;
    EXPECT_NEAR(a.norm(), b.norm(), 1e-12);
    EXPECT_NEAR(std::acos(a.normalized().dot(b.normalized())), angle, 1e-9) << joint_name(j);
    // Flexion curls towards the palm (-z for a palm facing the camera).
    EXPECT_LT(bent.joints[j].z(), rest.joints[j].z());
  }
}

// HSO scores finger samples with finger_joints: it must give forward_kinematics' joints bit for
// bit, for every finger, both sides, any global pose and thumb MCP abduction.
TEST(Kinematics, FingerJointsEqualForwardKinematics) {
  for (const Side side : {Side::kRight, Side::kLeft}) {
    HandShape shape;
    shape.side = side;
    const RestSkeleton s = make_rest_skeleton(shape);
    HandPose pose;
    pose.translation = {0.03, -0.02, 0.41};
    pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()));
    for (int a = 0; a < kAngleCount; ++a) pose.angles[a] = 0.05 + 0.11 * a;
    const PosedSkeleton full = forward_kinematics(s, pose);
    for (int f = 0; f < kFingerCount; ++f) {
      const std::array<Eigen::Vector3d, 4> joints = finger_joints(s, pose, f);
      for (int k = 0; k < 4; ++k) EXPECT_EQ(joints[k], full.joints[finger_root_joint(f) + k]) << finger_name(f) << " " << k;
    }
  }
}

TEST(Kinematics, GlobalTransformIsRigid) {
  const RestSkeleton s = make_rest_skeleton(HandShape{});
  HandPose pose;
  pose.angles[kRingMcpFlex] = 30 * kDeg;
  const PosedSkeleton a = forward_kinematics(s, pose);
  pose.translation = Eigen::Vector3d(0.1, -0.2, 0.5);
  pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d(1, 2, 3).normalized()));
  const PosedSkeleton b = forward_kinematics(s, pose);
  for (int j = 0; j < kJointCount; ++j)
    EXPECT_TRUE(b.joints[j].isApprox(pose.rotation * a.joints[j] + pose.translation, 1e-12));
}

TEST(Kinematics, LeftIsMirrorOfRight) {
  HandShape shape;
  const RestSkeleton right = make_rest_skeleton(shape);
  shape.side = Side::kLeft;
  const RestSkeleton left = make_rest_skeleton(shape);
  HandPose pose;
  pose.angles[kThumbCmcAbd] = 20 * kDeg;
  pose.angles[kIndexMcpAbd] = 10 * kDeg;
  pose.angles[kMiddlePipFlex] = 60 * kDeg;
  const PosedSkeleton r = forward_kinematics(right, pose), l = forward_kinematics(left, pose);
  for (int j = 0; j < kJointCount; ++j)
    EXPECT_TRUE(l.joints[j].isApprox(mirror_x() * r.joints[j], 1e-12)) << joint_name(j);
}

TEST(Kinematics, RestSkeletonFromJointsReproducesJoints) {
  const RestSkeleton s = make_rest_skeleton(HandShape{});
  const PosedSkeleton rest = forward_kinematics(s, HandPose{});
  const RestSkeleton t = rest_skeleton_from_joints(rest.joints, Side::kRight);
  const PosedSkeleton again = forward_kinematics(t, HandPose{});
  for (int j = 0; j < kJointCount; ++j)
    EXPECT_TRUE(again.joints[j].isApprox(rest.joints[j], 1e-9)) << joint_name(j);
  // Flexing the index PIP on the rebuilt skeleton curls towards the palm too.
  HandPose pose;
  pose.angles[kIndexPipFlex] = 0.5;
  EXPECT_LT(forward_kinematics(t, pose).joints[kIndexTip].z(), -0.01);
}

TEST(Kinematics, ShapeScalesBones) {
  HandShape big;
  big.hand_length = kHandLengthRange.max;
  big.finger_length_delta[kIndex] = 0.005;
  const PosedSkeleton p = forward_kinematics(make_rest_skeleton(big), HandPose{});
  EXPECT_NEAR((p.joints[kMiddleTip] - p.joints[kWrist]).norm(), big.hand_length, 1e-3);
  const PosedSkeleton ref = forward_kinematics(make_rest_skeleton(HandShape{}), HandPose{});
  const double index_ref = (ref.joints[kIndexTip] - ref.joints[kIndexMcp]).norm();
  const double index_big = (p.joints[kIndexTip] - p.joints[kIndexMcp]).norm();
  EXPECT_NEAR(index_big, index_ref * big.hand_length / kReferenceHandLength + 0.005, 1e-9);
}

TEST(Kinematics, ShapeOutOfRangeThrows) {
  HandShape shape;
  shape.hand_length = 0.3;
  EXPECT_THROW(make_rest_skeleton(shape), Error);
  shape = HandShape{};
  shape.palm_width_delta = -0.02;
  try {
    make_rest_skeleton(shape);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("palm_width_delta"), std::string::npos);
  }
}

}  // namespace
}  // namespace handforge::render
