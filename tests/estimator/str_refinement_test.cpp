// Data-driven kinematic refinement of the STR forest (thesis eq. 5.10-5.15): the 2-component vote
// mixtures, the per-viewpoint GMMs of the pose database, and an impossible detection moved back
// within the hand's limits while the possible ones stay where they were detected.
#include <gtest/gtest.h>

#include "estimator/str/kinematic_refinement.h"
#include "estimator/str/viewpoint.h"
#include "generator/posedb/pose_database_build.h"

namespace handforge::estimator {
namespace {

const generator::PoseDatabase& refinement_database() {
  static const generator::PoseDatabase db = [] {
    generator::PoseDatabaseOptions o;
    o.count = 2048;
    o.seed = 3;
    return generator::build_pose_database(o);
  }();
  return db;
}

const KinematicModel& kinematic_model() {
  static const KinematicModel m = KinematicModel::fit(refinement_database(), RefinementOptions{});
  return m;
}

constexpr int kFrontal = (1 * kPitchSteps + 2) * kYawSteps + 4;

// Database pose `index` seen from viewpoint `view`, 35 cm in front of the camera.
generator::JointArray placed(int index, int view) {
  const Eigen::Matrix3d R = viewpoint_rotation(view);
  generator::JointArray out = refinement_database().joints(index);
  for (auto& j : out) j = R * j + Eigen::Vector3d(0.01, -0.02, 0.35);
  return out;
}

std::array<VoteMixture, render::kJointCount> tight_votes(const generator::JointArray& joints) {
  std::array<VoteMixture, render::kJointCount> v;
  for (int j = 0; j < render::kJointCount; ++j) {
    v[j].mean = {joints[j], joints[j]};
    v[j].variance = {1e-6, 1e-6};
    v[j].weight = {1.0, 0.0};
  }
  return v;
}

TEST(StrRefinement, VoteMixtureFindsBothClusters) {
  std::vector<WeightedPoint> votes;
  for (int i = 0; i < 70; ++i) votes.push_back({Eigen::Vector3f(0.001f * (i % 5), 0, 0.3f), 1});
  for (int i = 0; i < 30; ++i) votes.push_back({Eigen::Vector3f(0.05f + 0.001f * (i % 5), 0, 0.3f), 1});
  MeanShiftOptions seeds;
  seeds.bandwidth_m = 0.01f;
  const VoteMixture m = fit_vote_mixture(votes, seeds);  // eq. 5.12
  EXPECT_NEAR(m.weight[0], 0.7, 0.01);
  EXPECT_NEAR(m.weight[1], 0.3, 0.01);
  EXPECT_NEAR(m.mean[0].x(), 0.002, 0.001);
  EXPECT_NEAR(m.mean[1].x(), 0.052, 0.001);
}

// Outlying votes widen a component, they do not move it: its mean stays at the votes' mode, the
// joint the forest alone reports (free EM means drift toward the outliers).
TEST(StrRefinement, VoteMixtureMeansStayAtTheModes) {
  std::vector<WeightedPoint> votes;
  for (int i = 0; i < 70; ++i) votes.push_back({Eigen::Vector3f(0.001f * (i % 5), 0, 0.3f), 1});
  for (int i = 0; i < 30; ++i) votes.push_back({Eigen::Vector3f(0.08f + 0.001f * (i % 5), 0, 0.3f), 1});
  for (int i = 0; i < 20; ++i) votes.push_back({Eigen::Vector3f(0.02f + 0.001f * i, 0.001f * (i % 3), 0.3f), 1});
  MeanShiftOptions seeds;
  seeds.bandwidth_m = 0.01f;
  std::vector<Mode> modes = mean_shift_modes(votes, seeds);
  ASSERT_EQ(modes.size(), 2u);
  const VoteMixture m = fit_vote_mixture(votes, seeds);
  EXPECT_LT((m.mean[0] - modes[0].xyz.cast<double>()).norm(), 1e-9);
  EXPECT_LT((m.mean[1] - modes[1].xyz.cast<double>()).norm(), 1e-9);
  EXPECT_GT(m.weight[0], m.weight[1]);
  EXPECT_GT(std::sqrt(m.variance[0]), 0.004);  // the outliers between the modes widen them
}

TEST(StrRefinement, GmmsAreTheDatabaseSeenFromEachViewpoint) {
  const Eigen::Matrix3d R = viewpoint_rotation(17);
  const auto frontal = kinematic_model().component(kFrontal, 3), turned = kinematic_model().component(17, 3);
  for (int j = 0; j < render::kJointCount; ++j) {
    EXPECT_LT((turned[j].mean - R * viewpoint_rotation(kFrontal).transpose() * frontal[j].mean).norm(), 1e-9);
    EXPECT_GT(turned[j].variance.minCoeff(), 0.0);
  }
}

TEST(StrRefinement, PossibleDetectionsStayWhereTheyWereDetected) {
  const generator::JointArray truth = placed(11, kFrontal);
  const JointEstimate e = kinematic_model().refine(kFrontal, tight_votes(truth), truth);
  for (int j = 0; j < render::kJointCount; ++j) EXPECT_LT((e.xyz_m[j] - truth[j]).norm(), 1e-9) << j;
}

TEST(StrRefinement, AnImpossibleDetectionIsMovedBackWithinTheLimits) {
  const int view = kFrontal + 1;  // yaw 40 degrees
  const generator::JointArray truth = placed(11, view);
  // The index fingertip detected 5 cm behind the back of the hand: bent ~90 degrees backwards.
  generator::JointArray detected = truth;
  const Eigen::Vector3d back = viewpoint_rotation(view) * Eigen::Vector3d::UnitZ();
  detected[render::kIndexTip] += 0.05 * back;
  const double bone = (truth[render::kIndexTip] - truth[render::kIndexDip]).norm();
  ASSERT_GT((detected[render::kIndexTip] - detected[render::kIndexDip]).norm(), 2 * bone);

  const JointEstimate e = kinematic_model().refine(view, tight_votes(detected), detected);
  const Eigen::Vector3d tip = e.xyz_m[render::kIndexTip];
  EXPECT_LT((tip - truth[render::kIndexTip]).norm(), 0.02) << "moved back near the true tip";
  EXPECT_LT(std::abs((tip - e.xyz_m[render::kIndexDip]).norm() - bone), 0.01) << "the distal bone keeps its length";
  EXPECT_LT(back.dot(tip - truth[render::kIndexTip]), 0.015) << "no longer behind the hand";
  EXPECT_EQ(e.confidence[render::kIndexTip], 0.0);
  for (int j = 0; j < render::kJointCount; ++j)
    if (j != render::kIndexTip) {
      EXPECT_LT((e.xyz_m[j] - detected[j]).norm(), 1e-9) << j;
    }
}

}  // namespace
}  // namespace handforge::estimator
