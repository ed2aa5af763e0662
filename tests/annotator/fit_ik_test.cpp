// IK (annotator/fit/ik_fit.h): angles from exact 3D joints within 2 mm (thesis §7.7), with a subset of
// joints, for a left hand, with the shape fitted from a starting pose (§4.1.1 step 2); deterministic.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include "annotator/fit/ik_fit.h"
#include "generator/sampling/pose_sampler.h"
#include "render/hand/joint_limits.h"
#include "render/hand/kinematics.h"
#include "render/hand/postures.h"
#include "tests/support/error_of.h"

namespace handforge::annotator {
namespace {

using namespace handforge::render;

HandPose camera_pose(const HandPose& articulation, double yaw) {
  HandPose p = articulation;
  p.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()));
  p.translation = {0.03, -0.02, 0.45};
  return p;
}

IkTarget target_of(const std::array<Eigen::Vector3d, kJointCount>& joints, uint32_t mask = 0x1FFFFF) {
  IkTarget t;
  for (int j = 0; j < kJointCount; ++j)
    if (mask >> j & 1u) t.joints[j] = joints[j];
  return t;
}

double mean_error(const std::array<Eigen::Vector3d, kJointCount>& a, const std::array<Eigen::Vector3d, kJointCount>& b) {
  double e = 0;
  for (int j = 0; j < kJointCount; ++j) e += (a[j] - b[j]).norm();
  return e / kJointCount;
}

TEST(FitIk, RecoversSampledPosesFromExactJointsWithinTwoMillimetres) {
  generator::PoseSamplerOptions so;
  so.sampler = "uniform";
  const auto sampler = generator::make_pose_sampler(so);
  const HandShape shape{.hand_length = 0.2, .hand_width = 0.09};
  const RestSkeleton skeleton = make_rest_skeleton(shape);
  double worst = 0;
  for (int i = 0; i < 6; ++i) {
    const HandPose truth = camera_pose(generator::sample_pose(*sampler, so, skeleton, 11, i), 0.5 * i);
    const auto joints = forward_kinematics(skeleton, truth).joints;
    const IkResult r = fit_ik(target_of(joints), shape);
    const double e = mean_error(forward_kinematics(skeleton, r.pose).joints, joints);
    EXPECT_LT(e, 0.002) << i << ": " << r.summary.brief_report();
    EXPECT_NEAR(r.summary.mean_error_m, e, 1e-9);
    EXPECT_TRUE(within_limits(r.pose));
    worst = std::max(worst, e);
  }
  RecordProperty("worst_mean_error_mm", std::to_string(worst * 1000));
}

TEST(FitIk, SubsetOfJointsAndLeftHand) {
  HandShape left;
  left.side = Side::kLeft;
  const RestSkeleton skeleton = make_rest_skeleton(left);
  const HandPose truth = camera_pose(posture("pinch"), -0.7);
  const auto joints = forward_kinematics(skeleton, truth).joints;
  // The NYU-like subset: wrist, MCPs, tips and the thumb (no PIP / DIP).
  const uint32_t mask = (1u << kWrist) | (1u << kThumbCmc) | (1u << kThumbMcp) | (1u << kThumbTip) |
                        (1u << kIndexMcp) | (1u << kIndexTip) | (1u << kMiddleMcp) | (1u << kMiddleTip) |
                        (1u << kRingMcp) | (1u << kRingTip) | (1u << kLittleMcp) | (1u << kLittleTip) |
                        (1u << kIndexPip) | (1u << kMiddlePip) | (1u << kRingPip) | (1u << kLittlePip);
  const IkResult r = fit_ik(target_of(joints, mask), left);
  EXPECT_LT(r.summary.mean_error_m, 0.002) << r.summary.brief_report();
  EXPECT_EQ(r.summary.joints, 16);
  // The unobserved DIPs come out close too, through the kinematic chain.
  EXPECT_LT(mean_error(forward_kinematics(skeleton, r.pose).joints, joints), 0.004);
}

TEST(FitIk, ShapeFromAStartingPoseFrame) {
  // The subject's hand is not the reference one; its open-hand frame gives the shape.
  HandShape subject{.hand_length = 0.178, .hand_width = 0.093};
  subject.finger_length_delta = {0.002, -0.003, 0.0, 0.003, -0.002};
  const RestSkeleton skeleton = make_rest_skeleton(subject);
  const auto joints = forward_kinematics(skeleton, camera_pose(posture("open"), 0.2)).joints;
  const IkResult r = fit_shape_to_joints(target_of(joints), Side::kRight);
  EXPECT_NEAR(r.shape.hand_length, subject.hand_length, 0.003) << r.summary.brief_report();
  EXPECT_NEAR(r.shape.hand_width, subject.hand_width, 0.004);
  EXPECT_LT(r.summary.mean_error_m, 0.0015) << r.summary.brief_report();
}

TEST(FitIk, DeterministicAtAnyThreadCount) {
  const RestSkeleton skeleton = make_rest_skeleton({});
  const auto joints = forward_kinematics(skeleton, camera_pose(posture("fist"), 1.0)).joints;
  IkOptions o;
  o.swarm.particles = 24;
  o.swarm.generations = 15;
  IkResult one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = fit_ik(target_of(joints), HandShape{}, o);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = fit_ik(target_of(joints), HandShape{}, o);
  }
  EXPECT_EQ(one.pose, two.pose);
  EXPECT_EQ(one.summary.rms_m, two.summary.rms_m);
}

TEST(FitIk, RefusesTooFewOrBadTargets) {
  IkTarget t;
  t.joints[kWrist] = Eigen::Vector3d(0, 0, 0.4);
  t.joints[kIndexTip] = Eigen::Vector3d(0, -0.1, 0.4);
  EXPECT_NE(handforge::testing::error_of([&] { fit_ik(t, HandShape{}); }).find("2 target joints, expected at least 4"),
            std::string::npos);
  t.joints[kMiddleTip] = Eigen::Vector3d(0, std::nan(""), 0.4);
  EXPECT_NE(handforge::testing::error_of([&] { fit_ik(t, HandShape{}); }).find("middle_tip is not finite"), std::string::npos);
  IkOptions o;
  o.lm_iterations = -1;
  EXPECT_NE(handforge::testing::error_of([&] { o.validate(); }).find("ik.lm_iterations = -1"), std::string::npos);
}

}  // namespace
}  // namespace handforge::annotator
