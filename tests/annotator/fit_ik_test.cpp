// IK (annotator/fit/ik_fit.h): angles from exact 3D joints within 2 mm (thesis §7.7), with a subset of
// joints, for a left hand, with the shape fitted from a starting pose (§4.1.1 step 2); deterministic.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cstdio>

#include "annotator/fit/ik_fit.h"
#include "generator/sampling/pose_sampler.h"
#include "generator/sampling/random.h"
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

// Several noisy frames of one hand pin its shape down better than any one of them: the joint noise
// (2 mm, as clicked joints carry) averages out over the frames.
TEST(FitIk, ShapeFromSeveralNoisyFramesBeatsOneFrame) {
  HandShape subject{.hand_length = 0.2, .hand_width = 0.08};
  subject.finger_length_delta = {0.003, -0.002, 0.002, 0.0, -0.003};
  const RestSkeleton skeleton = make_rest_skeleton(subject);
  const auto rest_joints = forward_kinematics(skeleton, HandPose{}).joints;
  auto shape_error = [&](const HandShape& s) {  // mean joint distance of the open hands, m
    return mean_error(forward_kinematics(make_rest_skeleton(s), HandPose{}).joints, rest_joints);
  };
  const char* postures[] = {"open", "spread", "point", "pinch", "open", "spread"};
  double single_sum = 0.0, multi_sum = 0.0;
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<IkTarget> targets;
    std::vector<std::array<Eigen::Vector3d, kJointCount>> truths;
    for (int f = 0; f < 5; ++f) {
      auto joints = forward_kinematics(skeleton, camera_pose(posture(postures[f]), 0.3 * f - 0.6)).joints;
      truths.push_back(joints);
      generator::Rng rng(generator::frame_seed(99, trial, f));
      for (auto& j : joints) j += 0.002 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
      targets.push_back(target_of(joints));
    }
    const MultiFrameShape multi = fit_shape_to_frames(targets, Side::kRight);
    ASSERT_EQ(multi.poses.size(), targets.size());
    EXPECT_LT(multi.summary.mean_error_m, 0.004) << multi.summary.brief_report();
    for (size_t f = 0; f < targets.size(); ++f)
      EXPECT_LT(mean_error(forward_kinematics(make_rest_skeleton(multi.shape), multi.poses[f]).joints, truths[f]), 0.004);
    double single = 0.0;
    for (const IkTarget& t : targets) single += shape_error(fit_shape_to_joints(t, Side::kRight).shape) / targets.size();
    single_sum += single;
    multi_sum += shape_error(multi.shape);
  }
  RecordProperty("shape_error_mm_single_vs_multi", std::to_string(single_sum / 3 * 1000) + " / " + std::to_string(multi_sum / 3 * 1000));
  std::printf("shape error, mean over trials: one frame %.2f mm, five frames %.2f mm\n", single_sum / 3 * 1000, multi_sum / 3 * 1000);
  EXPECT_LT(multi_sum, 0.8 * single_sum);
  EXPECT_LT(multi_sum / 3, 0.0012);
  // One frame is the single-frame fit.
  EXPECT_EQ(fit_shape_to_frames({target_of(rest_joints)}, Side::kRight).shape,
            fit_shape_to_joints(target_of(rest_joints), Side::kRight).shape);
  EXPECT_THROW(fit_shape_to_frames({}, Side::kRight), Error);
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
