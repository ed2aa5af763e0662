// Pose database queries (generator/posedb): the similarity alignment recovers known transforms,
// the canonical frame is viewpoint-invariant, and the masked kNN equals brute force over the whole
// database for random masks, with free and fixed scale, for right and left hands.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <tbb/global_control.h>

#include "generator/posedb/canonical_frame.h"
#include "generator/posedb/pose_database.h"
#include "generator/posedb/pose_database_build.h"
#include "generator/posedb/similarity_alignment.h"
#include "generator/sampling/random.h"
#include "render/hand/kinematics.h"
#include "render/hand/postures.h"
#include "tests/support/error_of.h"

namespace handforge::generator {
namespace {

using namespace handforge::render;

Eigen::Matrix3d random_rotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized().toRotationMatrix();
}

const PoseDatabase& small_db() {
  static const PoseDatabase db = [] {
    PoseDatabaseOptions o;
    o.count = 1500;
    o.seed = 7;
    o.pose.sampler = "uniform";
    o.vary_shape = true;
    return build_pose_database(o);
  }();
  return db;
}

// Brute force: align every pose with the SVD (Umeyama) path, sort by (residual, index).
std::vector<std::pair<double, int>> brute_force(const PoseDatabase& db, const JointArray& observed, JointMask mask,
                                                const PoseQueryOptions& o) {
  std::vector<Eigen::Vector3d> obs, model;
  for (int j = 0; j < kJointCount; ++j)
    if (mask >> j & 1u) obs.push_back(o.side == Side::kLeft ? Eigen::Vector3d(mirror_x() * observed[j]) : observed[j]);
  std::vector<std::pair<double, int>> all;
  for (int i = 0; i < db.size(); ++i) {
    const JointArray y = db.joints(i);
    model.clear();
    for (int j = 0; j < kJointCount; ++j)
      if (mask >> j & 1u) model.push_back(y[j]);
    all.emplace_back(align_similarity(obs, model, o.scale, o.fixed_scale).residual_m2, i);
  }
  std::sort(all.begin(), all.end());
  return all;
}

TEST(PosedbAlignment, RecoversAKnownSimilarityTransform) {
  Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::Vector3d> model(8), observed(8);
    const Eigen::Matrix3d r = random_rotation(rng);
    const double s = rng.uniform(0.5, 2.0);
    const Eigen::Vector3d t(rng.normal(), rng.normal(), rng.normal());
    for (int i = 0; i < 8; ++i) {
      model[i] = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 0.1;
      observed[i] = s * r * model[i] + t;
    }
    const Alignment a = align_similarity(observed, model, ScaleMode::kFree);
    EXPECT_NEAR(a.transform.scale, s, 1e-9);
    EXPECT_LT((a.transform.rotation - r).norm(), 1e-9);
    EXPECT_LT((a.transform.translation - t).norm(), 1e-9);
    EXPECT_LT(a.residual_m2, 1e-18);
    // Without scale the residual is what the fixed-scale formula says and matches the transform.
    const Alignment f = align_similarity(observed, model, ScaleMode::kFixed, 1.0);
    double direct = 0;
    for (int i = 0; i < 8; ++i) direct += (observed[i] - f.transform.apply(model[i])).squaredNorm();
    EXPECT_NEAR(f.residual_m2, direct, 1e-12 * (1 + direct));
    EXPECT_EQ(f.transform.scale, 1.0);
    EXPECT_NEAR(f.transform.rotation.determinant(), 1.0, 1e-12);
  }
}

TEST(PosedbAlignment, NewtonLambdaEqualsSingularValueSum) {
  Rng rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix3d h;
    for (int i = 0; i < 9; ++i) h(i / 3, i % 3) = rng.normal();
    if (trial % 4 == 0) h.col(2) = 0.3 * h.col(0) - h.col(1);  // rank 2: coplanar points
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(h);
    const Eigen::Vector3d sv = svd.singularValues();
    const double expected = sv(0) + sv(1) + (h.determinant() < 0 ? -sv(2) : sv(2));
    EXPECT_NEAR(max_rotation_trace(h, 10.0 * h.norm()), expected, 1e-10 * h.norm());
  }
}

TEST(PosedbCanonical, FrameIsViewpointInvariant) {
  const RestSkeleton skeleton = make_rest_skeleton({});
  HandPose pose = posture("point");
  const JointArray local = forward_kinematics(skeleton, pose).joints;
  const JointArray canonical = to_canonical(local);
  // The model frame of an unrotated hand is the canonical frame up to the small tilt of the palm.
  const Eigen::Matrix3d tilt = canonical_transform(local).linear();
  EXPECT_LT(Eigen::AngleAxisd(tilt).angle(), 10.0 * std::numbers::pi / 180.0);
  EXPECT_LT(canonical[kWrist].norm(), 1e-12);
  EXPECT_LT(canonical[kMiddleMcp].x(), 1e-9);
  EXPECT_LT(canonical[kMiddleMcp].y(), 0.0);
  Rng rng(11);
  pose.rotation = Eigen::Quaterniond(random_rotation(rng));
  pose.translation = {0.1, -0.05, 0.5};
  const JointArray moved = to_canonical(forward_kinematics(skeleton, pose).joints);
  for (int j = 0; j < kJointCount; ++j) EXPECT_LT((moved[j] - canonical[j]).norm(), 1e-9) << j;
  // A left hand lands on the right hand's canonical joints.
  HandShape left_shape;
  left_shape.side = Side::kLeft;
  const JointArray left = to_canonical(forward_kinematics(make_rest_skeleton(left_shape), pose).joints, Side::kLeft);
  for (int j = 0; j < kJointCount; ++j) EXPECT_LT((left[j] - canonical[j]).norm(), 1e-9) << j;
}

void expect_equals_brute_force(const PoseDatabase& db, const JointArray& observed, JointMask mask,
                               const PoseQueryOptions& o) {
  PoseQueryStats stats;
  const std::vector<PoseMatch> got = db.nearest(observed, mask, o, &stats);
  const auto expected = brute_force(db, observed, mask, o);
  ASSERT_EQ(static_cast<int>(got.size()), std::min(o.k, db.size()));
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_NEAR(got[i].residual_m2, expected[i].first, 1e-12 + 1e-9 * expected[i].first) << "rank " << i;
    // Equal indices unless two poses tie within rounding.
    if (got[i].index != expected[i].second) {
      EXPECT_NEAR(expected[i].first, expected[std::min(i + 1, expected.size() - 1)].first, 1e-12) << "rank " << i;
    }
  }
  EXPECT_EQ(stats.scanned, db.size());
  EXPECT_GE(stats.verified, static_cast<int64_t>(got.size()));
}

TEST(PosedbQuery, EqualsBruteForceForRandomMasks) {
  const PoseDatabase& db = small_db();
  const RestSkeleton other = make_rest_skeleton({.hand_length = 0.2, .hand_width = 0.09});
  Rng rng(17);
  for (int trial = 0; trial < 24; ++trial) {
    // A mask of 3..21 joints, and an observation: a pose not in the database, seen from anywhere.
    JointMask mask = 0;
    const int want = 3 + static_cast<int>(rng.below(19));
    while (mask_count(mask) < want) mask |= 1u << rng.below(kJointCount);
    HandPose pose = posture(posture_names()[rng.below(posture_names().size())]);
    for (double& a : pose.angles) a += rng.normal(0.0, 0.1);
    pose.angles[kThumbMcpAbd] = 0;
    pose.rotation = Eigen::Quaterniond(random_rotation(rng));
    pose.translation = {rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(0.3, 0.6)};
    JointArray observed = forward_kinematics(other, pose).joints;
    for (auto& p : observed) p += Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 0.003;
    PoseQueryOptions o;
    o.k = 1 + static_cast<int>(rng.below(12));
    o.scale = trial % 2 ? ScaleMode::kFixed : ScaleMode::kFree;
    o.fixed_scale = 1.05;
    SCOPED_TRACE("trial " + std::to_string(trial) + " mask " + std::to_string(mask));
    expect_equals_brute_force(db, observed, mask, o);
  }
}

TEST(PosedbQuery, FindsAStoredPoseUnderAnySimilarityAndItsPlacement) {
  const PoseDatabase& db = small_db();
  Rng rng(23);
  for (int trial = 0; trial < 8; ++trial) {
    const int index = static_cast<int>(rng.below(db.size()));
    const Side side = trial % 2 ? Side::kLeft : Side::kRight;
    // The stored pose posed in the camera frame with its own shape (scaled), of either side.
    HandPose pose = db.articulation(index);
    pose.rotation = Eigen::Quaterniond(random_rotation(rng));
    pose.translation = {rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(0.3, 0.6)};
    HandShape shape = db.shape(index);
    shape.side = side;
    const JointArray observed = forward_kinematics(make_rest_skeleton(shape), pose).joints;
    JointMask mask = kAllJoints & ~(1u << kIndexTip) & ~(1u << kThumbIp);
    PoseQueryOptions o;
    o.k = 3;
    o.side = side;
    const std::vector<PoseMatch> m = db.nearest(observed, mask, o);
    ASSERT_EQ(m.size(), 3u);
    EXPECT_EQ(m[0].index, index);
    EXPECT_LT(m[0].rms_m, 1e-6);
    EXPECT_NEAR(m[0].transform.scale, 1.0, 1e-5);
    EXPECT_NEAR(m[0].transform.rotation.determinant(), side == Side::kLeft ? -1.0 : 1.0, 1e-9);
    // The placed pose reproduces the observation, all 21 joints.
    const HandPose placed = db.placed_pose(m[0], side);
    const JointArray again = forward_kinematics(make_rest_skeleton(db.scaled_shape(m[0], side)), placed).joints;
    for (int j = 0; j < kJointCount; ++j) EXPECT_LT((again[j] - observed[j]).norm(), 1e-5) << j;
    expect_equals_brute_force(db, observed, mask, o);
  }
}

TEST(PosedbQuery, SameAnswerAtAnyThreadCount) {
  const PoseDatabase& db = small_db();
  JointArray observed = db.joints(42);
  for (auto& p : observed) p = 1.1 * p + Eigen::Vector3d(0, 0, 0.4);
  const JointMask mask = 0x1F0F1;
  PoseQueryOptions o;
  o.k = 10;
  std::vector<PoseMatch> one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = db.nearest(observed, mask, o);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = db.nearest(observed, mask, o);
  }
  ASSERT_EQ(one.size(), two.size());
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].index, two[i].index);
    EXPECT_EQ(one[i].residual_m2, two[i].residual_m2);
  }
}

TEST(PosedbQuery, RefusesBadQueries) {
  const PoseDatabase& db = small_db();
  const JointArray observed = db.joints(0);
  using handforge::testing::error_of;
  EXPECT_NE(error_of([&] { db.nearest(observed, 0x3); }).find("at least 3"), std::string::npos);
  EXPECT_NE(error_of([&] { db.nearest(observed, 1u << 25); }).find("beyond the 21"), std::string::npos);
  PoseQueryOptions o;
  o.k = 0;
  EXPECT_NE(error_of([&] { db.nearest(observed, kAllJoints, o); }).find("k = 0"), std::string::npos);
  JointArray bad = observed;
  bad[kIndexTip].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of([&] { db.nearest(bad, kAllJoints); }).find("index_tip is not finite"), std::string::npos);
  EXPECT_NE(error_of([&] { PoseDatabase().nearest(observed, kAllJoints); }).find("empty"), std::string::npos);
}

}  // namespace
}  // namespace handforge::generator
