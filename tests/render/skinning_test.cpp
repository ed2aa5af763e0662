// Skinning properties on a small fixture mesh bound to the parametric skeleton: a cloud of vertices
// placed along every bone, weighted to that bone and its parent.
#include "render/hand/skinning.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cstring>
#include <random>

#include "core/error.h"

#include "render/hand/postures.h"

namespace handforge::render {
namespace {

HandModel fixture_model() {
  HandModel model;
  model.skeleton = make_rest_skeleton(HandShape{});
  model.shape = HandShape{};
  model.source = "fixture";
  const PosedSkeleton rest = forward_kinematics(model.skeleton, HandPose{});
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f), n(-0.008f, 0.008f);
  const int per_bone = 40;
  model.mesh.vertices.resize(kBoneCount * per_bone, 3);
  model.mesh.bone_index.setZero(kBoneCount * per_bone, kMaxInfluences);
  model.mesh.bone_weight.setZero(kBoneCount * per_bone, kMaxInfluences);
  for (int b = 0; b < kBoneCount; ++b) {
    const int j = bone_joint(b);
    const int child = b == 0 ? kMiddleMcp : j + 1;
    const int parent_bone = b == 0 ? 0 : joint_bone(joint_parent(j));
    for (int k = 0; k < per_bone; ++k) {
      const int v = b * per_bone + k;
      const float t = u(rng);
      const Eigen::Vector3d p = rest.joints[j] + t * (rest.joints[child] - rest.joints[j]);
      model.mesh.vertices.row(v) = p.cast<float>().transpose() + Eigen::RowVector3f(n(rng), n(rng), n(rng));
      model.mesh.bone_index(v, 0) = b;
      model.mesh.bone_index(v, 1) = parent_bone;
      model.mesh.bone_weight(v, 0) = 0.5f + 0.5f * t;
      model.mesh.bone_weight(v, 1) = 0.5f - 0.5f * t;
      model.mesh.vertex_part.push_back(bone_part(b));
    }
  }
  model.bind();
  return model;
}

TEST(Skinning, RestPoseReproducesRestMesh) {
  const HandModel m = fixture_model();
  const VerticesF out = pose_mesh(m, HandPose{});
  EXPECT_LT((out - m.mesh.vertices).cwiseAbs().maxCoeff(), 1e-6f);
}

TEST(Skinning, RigidGlobalMotionEqualsRigidlyMovedMesh) {
  const HandModel m = fixture_model();
  HandPose pose = posture("victory");
  const VerticesF local = pose_mesh(m, pose);
  pose.translation = Eigen::Vector3d(0.05, -0.02, 0.55);
  pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(2.0, Eigen::Vector3d(-1, 0.5, 0.2).normalized()));
  const VerticesF moved = pose_mesh(m, pose);
  const Eigen::Matrix3f r = pose.rotation.toRotationMatrix().cast<float>();
  const Eigen::RowVector3f t = pose.translation.cast<float>().transpose();
  for (int v = 0; v < m.mesh.vertex_count(); ++v)
    EXPECT_LT((moved.row(v) - (local.row(v) * r.transpose() + t)).norm(), 1e-6f) << v;
}

TEST(Skinning, VertexOfOneBoneFollowsItsJointFrame) {
  // A vertex weighted fully to one bone moves exactly with that bone's frame.
  HandModel m = fixture_model();
  m.mesh.bone_weight.row(5 * 40).setZero();
  m.mesh.bone_weight(5 * 40, 0) = 1.0f;
  HandPose pose = posture("claw");
  const VerticesF out = pose_mesh(m, pose);
  const PosedSkeleton rest = forward_kinematics(m.skeleton, HandPose{});
  const PosedSkeleton posed = forward_kinematics(m.skeleton, pose);
  const Eigen::Vector3d v = m.mesh.vertices.row(5 * 40).transpose().cast<double>();
  const Eigen::Vector3d expected = posed.frames[bone_joint(5)] * (rest.frames[bone_joint(5)].inverse() * v);
  EXPECT_LT((out.row(5 * 40).transpose().cast<double>() - expected).norm(), 1e-6);
}

TEST(Skinning, ShapeScalesTheMeshWithTheBones) {
  const HandModel m = fixture_model();
  HandShape longer;
  longer.hand_length = kHandLengthRange.max;
  const VerticesF ref = pose_mesh(m, HandPose{});
  const VerticesF big = pose_mesh(m, HandPose{}, longer);
  EXPECT_LT(big.col(1).minCoeff(), ref.col(1).minCoeff() * 1.05f);  // fingers reach further (-y)
  HandShape other_side = longer;
  other_side.side = Side::kLeft;
  EXPECT_THROW(pose_mesh(m, HandPose{}, other_side), Error);
}

TEST(Skinning, ParallelResultIsIdenticalToSerial) {
  const HandModel m = fixture_model();
  const SkinMatrices mats = skin_matrices(m, forward_kinematics(m.skeleton, posture("ok")));
  VerticesF a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    skin(m.mesh, mats, a);
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    skin(m.mesh, mats, b);
  }
  EXPECT_TRUE(a == b);
}

// The blend written one vertex at a time, as the definition reads: sum over the used influences in
// index order of w * (M v).
VerticesF skin_vertex_by_vertex(const HandMesh& mesh, const SkinMatrices& matrices) {
  VerticesF out(mesh.vertices.rows(), 3);
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i) {
    const float x = mesh.vertices(i, 0), y = mesh.vertices(i, 1), z = mesh.vertices(i, 2);
    float o[3] = {0.0f, 0.0f, 0.0f};
    for (int k = 0; k < kMaxInfluences; ++k) {
      const float w = mesh.bone_weight(i, k);
      if (w == 0.0f) continue;
      const Eigen::Matrix<float, 3, 4>& m = matrices[mesh.bone_index(i, k)];
      for (int r = 0; r < 3; ++r) o[r] += w * (m(r, 0) * x + m(r, 1) * y + m(r, 2) * z + m(r, 3));
    }
    out.row(i) << o[0], o[1], o[2];
  }
  return out;
}

TEST(Skinning, BitIdenticalToTheBlendOneVertexAtATime) {
  HandModel m = fixture_model();
  // Influence counts 1 to 4, in a mixed order, and one vertex whose bones share a group with others.
  for (int v = 0; v < m.mesh.vertex_count(); v += 7) {
    m.mesh.bone_index(v, 2) = static_cast<uint8_t>((v / 7) % kBoneCount);
    m.mesh.bone_weight(v, 2) = 0.125f;
    if (v % 3 == 0) {
      m.mesh.bone_index(v, 3) = 1;
      m.mesh.bone_weight(v, 3) = 0.0625f;
    }
  }
  for (int v = 1; v < m.mesh.vertex_count(); v += 11) {
    m.mesh.bone_weight(v, 0) = 1.0f;
    m.mesh.bone_weight(v, 1) = 0.0f;
  }
  const Skinner skinner(m.mesh);
  for (const char* name : {"ok", "fist", "victory"}) {
    HandPose pose = posture(name);
    pose.translation = Eigen::Vector3d(0.03, -0.01, 0.45);
    pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, 1.0, -0.2).normalized()));
    const SkinMatrices mats = skin_matrices(m, forward_kinematics(m.skeleton, pose));
    VerticesF out;
    skinner.skin(mats, out);
    const VerticesF expected = skin_vertex_by_vertex(m.mesh, mats);
    ASSERT_EQ(out.rows(), expected.rows());
    EXPECT_EQ(std::memcmp(out.data(), expected.data(), sizeof(float) * out.size()), 0) << name;
  }
}

}  // namespace
}  // namespace handforge::render
