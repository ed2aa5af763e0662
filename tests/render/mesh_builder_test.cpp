#include "render/hand/mesh_builder.h"

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>

#include "core/error.h"
#include "core/units.h"
#include "render/hand/gltf_writer.h"
#include "render/hand/mesh_checks.h"
#include "render/hand/mesh_snapshot.h"
#include "render/hand/part_palette.h"
#include "render/hand/postures.h"
#include "render/hand/skinning.h"

namespace handforge::render {
namespace {

namespace fs = std::filesystem;
constexpr double kCoarse = 0.004;  // m: ~16K triangles, for properties that do not need 20K

// The default-resolution model takes seconds to mesh: build it once per test binary.
const HandModel& default_model() {
  static const HandModel model = build_default_model();
  return model;
}
const HandModel& coarse_model() {
  static const HandModel model = [] {
    MeshBuildOptions o;
    o.resolution = kCoarse;
    return build_default_model(o);
  }();
  return model;
}

fs::path temp_dir() {
  const fs::path dir = fs::temp_directory_path() / ("handforge_mesh_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(MeshBuilder, DefaultMeshIsAClosedOutwardManifoldWithEnoughTriangles) {
  const HandMesh& m = default_model().mesh;
  const MeshTopologyReport r = check_topology(m);
  EXPECT_GE(r.triangles, 20000);
  EXPECT_LE(r.triangles, 40000);
  EXPECT_TRUE(r.watertight);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.nonmanifold_edges, 0);
  EXPECT_TRUE(r.consistent_orientation);
  EXPECT_EQ(r.degenerate_triangles, 0);
  EXPECT_GT(r.min_triangle_area, kDegenerateArea);
  EXPECT_EQ(r.invalid_indices, 0);
  EXPECT_EQ(r.unreferenced_vertices, 0);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.euler_characteristic, 2);  // a sphere: no handles, fingers do not fuse into loops
  EXPECT_TRUE(r.outward_orientation);
  // A real adult hand with a 5 cm forearm stub: a few hundred cm^3.
  EXPECT_GT(r.signed_volume, 250e-6);
  EXPECT_LT(r.signed_volume, 600e-6);
  EXPECT_LT(r.max_edge_length, 0.01);
}

TEST(MeshBuilder, EveryPartIsPresentAndTrianglePartsAreSet) {
  const HandMesh& m = default_model().mesh;
  std::array<int, kPartCount + 1> vertex_count{}, triangle_count{};
  for (uint8_t p : m.vertex_part) {
    ASSERT_GE(p, 1);
    ASSERT_LE(p, kPartCount);
    ++vertex_count[p];
  }
  ASSERT_EQ(static_cast<int>(m.triangle_part.size()), m.triangle_count());
  for (uint8_t p : m.triangle_part) {
    ASSERT_GE(p, 1);
    ASSERT_LE(p, kPartCount);
    ++triangle_count[p];
  }
  for (int p = 1; p <= kPartCount; ++p) {
    EXPECT_GT(vertex_count[p], 50) << part_code(p);
    EXPECT_GT(triangle_count[p], 50) << part_code(p);
  }
}

TEST(MeshBuilder, PartsFollowTheSkeleton) {
  // The vertex nearest to each joint position belongs to the bone at or just before that joint,
  // and fingertip joints lie on the skin.
  const HandModel& model = default_model();
  const PosedSkeleton rest = forward_kinematics(model.skeleton, HandPose{});
  MeshBuildOptions o;
  for (int f = 0; f < kFingerCount; ++f) {
    const int tip = finger_root_joint(f) + 3;
    EXPECT_NEAR(default_hand_sdf(o, rest.joints[tip]), 0.0, 2e-4) << joint_name(tip);
    Eigen::Index nearest = 0;
    (model.mesh.vertices.cast<double>().rowwise() - rest.joints[tip].transpose())
        .rowwise().squaredNorm().minCoeff(&nearest);
    EXPECT_EQ(model.mesh.vertex_part[nearest], bone_part(joint_bone(tip - 1))) << joint_name(tip);
  }
  for (int j = 0; j < kJointCount; ++j)
    if (joint_index_in_finger(j) != 3) { EXPECT_LT(default_hand_sdf(o, rest.joints[j]), -0.004) << j; }
  // Fingers stay separate beyond the web: half way along the proximal phalanges, the point midway
  // between two adjacent fingers is outside the skin.
  for (int f = kIndex; f < kLittle; ++f) {
    const int a = finger_root_joint(f), b = finger_root_joint(f + 1);
    const Eigen::Vector3d mid_a = 0.35 * rest.joints[a] + 0.65 * rest.joints[a + 1];
    const Eigen::Vector3d mid_b = 0.35 * rest.joints[b] + 0.65 * rest.joints[b + 1];
    EXPECT_GT(default_hand_sdf(o, 0.5 * (mid_a + mid_b)), 0.0) << finger_name(f);
  }
  // Palm thickness at its centre: 25-30 mm along z.
  const Eigen::Vector3d centre(0.0, -0.05, 0.0);
  double lo = 0, hi = 0;
  for (double z = 0; z > -0.05 && default_hand_sdf(o, centre + Eigen::Vector3d(0, 0, z)) < 0; z -= 1e-4) lo = z;
  for (double z = 0; z < 0.05 && default_hand_sdf(o, centre + Eigen::Vector3d(0, 0, z)) < 0; z += 1e-4) hi = z;
  EXPECT_GT(hi - lo, 0.024);
  EXPECT_LT(hi - lo, 0.031);
}

TEST(MeshBuilder, WeightsAreNormalisedSortedAndAtMostFour) {
  const HandMesh& m = default_model().mesh;
  ASSERT_EQ(m.bone_weight.rows(), m.vertex_count());
  ASSERT_EQ(m.bone_index.rows(), m.vertex_count());
  int blended = 0;
  for (int v = 0; v < m.vertex_count(); ++v) {
    double sum = 0.0;
    for (int k = 0; k < kMaxInfluences; ++k) {
      const float w = m.bone_weight(v, k);
      ASSERT_GE(w, 0.0f);
      ASSERT_LT(m.bone_index(v, k), kBoneCount);
      if (k > 0) { ASSERT_LE(w, m.bone_weight(v, k - 1)) << "vertex " << v; }
      if (w == 0.0f) { ASSERT_EQ(m.bone_index(v, k), 0) << "unused influence must be bone 0"; }
      if (w > 0.0f) {
        for (int l = 0; l < k; ++l) ASSERT_NE(m.bone_index(v, l), m.bone_index(v, k));
      }
      sum += w;
    }
    ASSERT_NEAR(sum, 1.0, 1e-5) << "vertex " << v;
    blended += m.bone_weight(v, 1) > 0.1f;
  }
  // Joints are smooth: a good share of vertices is blended between bones.
  EXPECT_GT(blended, m.vertex_count() / 10);
  // The skin of one finger never follows the neighbouring finger's middle or distal bones.
  for (int v = 0; v < m.vertex_count(); ++v) {
    const int part = m.vertex_part[v];
    if (part < bone_part(joint_bone(kIndexPip)) || part > kPartForearm - 1) continue;
    const int finger = joint_finger(bone_joint(part_bone(part)));
    for (int k = 0; k < kMaxInfluences; ++k) {
      if (m.bone_weight(v, k) == 0.0f) continue;
      const int b = m.bone_index(v, k);
      const int j = bone_joint(b);
      if (b != 0 && joint_index_in_finger(j) > 0) { EXPECT_EQ(joint_finger(j), finger) << v; }
    }
  }
}

TEST(MeshBuilder, ZeroPoseSkinningReproducesTheRestVertices) {
  const HandModel& model = default_model();
  const VerticesF posed = pose_mesh(model, HandPose{});
  EXPECT_LT((posed - model.mesh.vertices).cwiseAbs().maxCoeff(), 1e-6f);
}

TEST(MeshBuilder, GlobalMotionMovesTheMeshRigidly) {
  const HandModel& model = default_model();
  HandPose pose;
  pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(1.3, Eigen::Vector3d(0.3, -1, 2).normalized()));
  pose.translation = Eigen::Vector3d(0.05, -0.02, 0.45);
  const VerticesF posed = pose_mesh(model, pose);
  const Eigen::Matrix3f r = pose.rotation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f t = pose.translation.cast<float>();
  float worst = 0.0f;
  for (int v = 0; v < model.mesh.vertex_count(); ++v) {
    const Eigen::Vector3f expected = r * model.mesh.vertices.row(v).transpose() + t;
    worst = std::max(worst, (posed.row(v).transpose() - expected).norm());
  }
  EXPECT_LT(worst, 2e-6f);
}

TEST(MeshBuilder, BendingOneFingerMovesOnlySkinWeightedToIt) {
  const HandModel& model = default_model();
  HandPose pose;
  pose.angles[kIndexPipFlex] = 60 * kDeg;
  const VerticesF posed = pose_mesh(model, pose);
  const int pip_bone = joint_bone(kIndexPip), dip_bone = joint_bone(kIndexDip);
  int moved = 0;
  for (int v = 0; v < model.mesh.vertex_count(); ++v) {
    bool influenced = false;
    for (int k = 0; k < kMaxInfluences; ++k)
      influenced |= model.mesh.bone_weight(v, k) > 0.0f &&
                    (model.mesh.bone_index(v, k) == pip_bone || model.mesh.bone_index(v, k) == dip_bone);
    const float d = (posed.row(v) - model.mesh.vertices.row(v)).norm();
    if (!influenced) { EXPECT_LT(d, 1e-6f) << v; }
    moved += d > 1e-3f;
    if (model.mesh.vertex_part[v] == bone_part(dip_bone)) { EXPECT_GT(d, 0.005f) << v; }
  }
  EXPECT_GT(moved, 300);
}

TEST(MeshBuilder, LeftHandIsTheMirrorOfTheRightAndStillWatertight) {
  const HandModel& right = coarse_model();
  const HandModel left = mirrored(right);
  const MeshTopologyReport r = check_topology(left.mesh);
  EXPECT_TRUE(r.watertight);
  EXPECT_TRUE(r.outward_orientation);
  EXPECT_NEAR(r.signed_volume, check_topology(right.mesh).signed_volume, 1e-9);
  const HandPose pose = posture("point");
  const VerticesF a = pose_mesh(right, pose);
  const VerticesF b = pose_mesh(left, pose);
  VerticesF mirrored_a = a;
  mirrored_a.col(0) *= -1.0f;
  EXPECT_LT((b - mirrored_a).cwiseAbs().maxCoeff(), 1e-6f);
}

TEST(MeshBuilder, BuildingTwiceGivesByteIdenticalGlb) {
  MeshBuildOptions o;
  o.resolution = kCoarse;
  const fs::path dir = temp_dir();
  write_glb(build_default_model(o), (dir / "a.glb").string());
  write_glb(build_default_model(o), (dir / "b.glb").string());
  const std::string a = read_bytes(dir / "a.glb"), b = read_bytes(dir / "b.glb");
  EXPECT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(fs::exists(dir / "a.glb.tmp"));
  fs::remove_all(dir);
}

// The committed asset is what `handforge model build` makes from this source: a change to the
// skeleton, the mesher or the writer without a rebuilt asset fails here. Under any compiler its
// vertices lie on this source's surface (default_hand_sdf). Its bytes are compared only in GCC
// builds, the compiler that wrote it: CGAL's surface mesher, given a bit-identical field and
// skeleton, places its vertices differently when built by clang 14 (-O1, ASan: 7354 vertices at
// kCoarse where GCC 12 -O3 gives 7265; -frounding-math, which CGAL's CMake adds for GCC only, does
// not change that), so those bytes are compiler-specific (docs/reliability.md).
TEST(MeshBuilder, CommittedDefaultAssetIsUpToDate) {
  const std::string path = std::string(HANDFORGE_SOURCE_DIR) + "/assets/models/default_hand.glb";
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumMeshes, 1u);
  const aiMesh* mesh = scene->mMeshes[0];
  const MeshBuildOptions options;
  double farthest = 0.0;
  for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
    const aiVector3D& p = mesh->mVertices[v];
    farthest = std::max(farthest, std::abs(default_hand_sdf(options, Eigen::Vector3d(p.x, p.y, p.z))));
  }
  EXPECT_LT(farthest, 1e-5) << "a vertex of assets/models/default_hand.glb is off this source's surface: "
                               "the asset is stale, run 'handforge model build'";
#if defined(__GNUC__) && !defined(__clang__)
  const fs::path dir = temp_dir();
  write_glb(default_model(), (dir / "default.glb").string());
  EXPECT_TRUE(read_bytes(dir / "default.glb") == read_bytes(path))
      << "assets/models/default_hand.glb is stale: run 'handforge model build'";
  fs::remove_all(dir);
#endif
}

TEST(MeshBuilder, GlbReadsBackThroughAssimp) {
  const HandModel& model = coarse_model();
  const fs::path dir = temp_dir();
  const std::string path = (dir / "hand.glb").string();
  write_glb(model, path);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumMeshes, 1u);
  const aiMesh* mesh = scene->mMeshes[0];
  const HandMesh& m = model.mesh;
  ASSERT_EQ(static_cast<int>(mesh->mNumVertices), m.vertex_count());
  ASSERT_EQ(static_cast<int>(mesh->mNumFaces), m.triangle_count());
  ASSERT_TRUE(mesh->HasVertexColors(0));
  ASSERT_TRUE(mesh->HasNormals());
  for (int v = 0; v < m.vertex_count(); ++v) {
    ASSERT_EQ(mesh->mVertices[v].x, m.vertices(v, 0));
    ASSERT_EQ(mesh->mVertices[v].z, m.vertices(v, 2));
    const aiColor4D c = mesh->mColors[0][v];
    const Rgb8 rgb{static_cast<uint8_t>(std::lround(c.r * 255)),
                   static_cast<uint8_t>(std::lround(c.g * 255)),
                   static_cast<uint8_t>(std::lround(c.b * 255))};
    ASSERT_EQ(part_from_colour(rgb), m.vertex_part[v]) << "vertex " << v;
  }
  for (int t = 0; t < m.triangle_count(); ++t) {
    ASSERT_EQ(mesh->mFaces[t].mNumIndices, 3u);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(static_cast<int>(mesh->mFaces[t].mIndices[k]), m.triangles(t, k));
  }
  // Bones: the canonical joint names, with the weights we wrote.
  ASSERT_EQ(mesh->mNumBones, static_cast<unsigned>(kBoneCount));
  std::vector<double> weight_sum(m.vertex_count(), 0.0);
  for (unsigned i = 0; i < mesh->mNumBones; ++i) {
    const aiBone* bone = mesh->mBones[i];
    const int b = joint_bone(joint_from_name(bone->mName.C_Str()));
    ASSERT_GE(b, 0) << bone->mName.C_Str();
    for (unsigned k = 0; k < bone->mNumWeights; ++k) {
      const int v = static_cast<int>(bone->mWeights[k].mVertexId);
      float expected = 0.0f;
      for (int l = 0; l < kMaxInfluences; ++l)
        if (m.bone_index(v, l) == b) expected += m.bone_weight(v, l);
      EXPECT_NEAR(bone->mWeights[k].mWeight, expected, 1e-6);
      weight_sum[v] += bone->mWeights[k].mWeight;
    }
  }
  for (int v = 0; v < m.vertex_count(); ++v) ASSERT_NEAR(weight_sum[v], 1.0, 1e-5) << v;
  // Hierarchy: every joint node (and fingertip) exists, parented as in the skeleton, and sits at
  // the rest joint position.
  const PosedSkeleton rest = forward_kinematics(model.skeleton, HandPose{});
  for (int j = 0; j < kJointCount; ++j) {
    const aiNode* node = scene->mRootNode->FindNode(std::string(joint_name(j)).c_str());
    ASSERT_NE(node, nullptr) << joint_name(j);
    if (joint_parent(j) >= 0) {
      ASSERT_NE(node->mParent, nullptr);
      EXPECT_EQ(std::string(node->mParent->mName.C_Str()), joint_name(joint_parent(j)));
    }
    aiMatrix4x4 world = node->mTransformation;
    for (const aiNode* p = node->mParent; p; p = p->mParent) world = p->mTransformation * world;
    EXPECT_NEAR(world.a4, rest.joints[j].x(), 1e-5) << joint_name(j);
    EXPECT_NEAR(world.b4, rest.joints[j].y(), 1e-5) << joint_name(j);
    EXPECT_NEAR(world.c4, rest.joints[j].z(), 1e-5) << joint_name(j);
  }
  fs::remove_all(dir);
}

TEST(MeshBuilder, GlbWriterRejectsInconsistentModels) {
  HandModel model = coarse_model();
  model.mesh.vertex_part[3] = 0;
  EXPECT_THROW(write_glb(model, (temp_dir() / "bad.glb").string()), Error);
  model = coarse_model();
  model.mesh.triangles(0, 1) = model.mesh.vertex_count();
  EXPECT_THROW(write_glb(model, (temp_dir() / "bad.glb").string()), Error);
  EXPECT_FALSE(fs::exists(temp_dir() / "bad.glb"));
  EXPECT_THROW(write_glb(coarse_model(), "/nonexistent_dir_handforge/x.glb"), Error);
  fs::remove_all(temp_dir());
}

TEST(MeshBuilder, OptionsAreValidated) {
  MeshBuildOptions o;
  EXPECT_NO_THROW(o.validate());
  o.resolution = 0.0;
  try {
    o.validate();
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos);
  }
  o = {};
  o.finger_blend = 0.05;
  EXPECT_THROW(build_default_model(o), Error);
}

TEST(MeshChecks, DetectsHolesFlipsAndDegenerates) {
  // A tetrahedron, CCW seen from outside.
  HandMesh m;
  m.vertices.resize(4, 3);
  m.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.triangles.resize(4, 3);
  m.triangles << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  MeshTopologyReport r = check_topology(m);
  EXPECT_TRUE(r.watertight);
  EXPECT_TRUE(r.outward_orientation);
  EXPECT_NEAR(r.signed_volume, 1.0 / 6.0, 1e-12);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_NEAR(r.min_triangle_area, 0.5, 1e-12);

  HandMesh flipped = m;
  flipped.triangles.row(3) << 1, 3, 2;
  r = check_topology(flipped);
  EXPECT_FALSE(r.consistent_orientation);
  EXPECT_FALSE(r.watertight);

  HandMesh open = m;
  open.triangles.conservativeResize(3, 3);
  r = check_topology(open);
  EXPECT_EQ(r.boundary_edges, 3);
  EXPECT_FALSE(r.watertight);

  HandMesh flat = m;
  flat.vertices.row(3) << 0.5f, 0.5f, 0.0f;  // all four points coplanar: triangle 1-2-3 has no area
  r = check_topology(flat);
  EXPECT_GE(r.degenerate_triangles, 1);
}

TEST(MeshSnapshot, PostureSheetShowsPartColours) {
  PostureSheetOptions o;
  o.postures = {"open", "fist"};
  o.tile = 128;
  const cv::Mat sheet = render_posture_sheet(coarse_model(), o);
  ASSERT_EQ(sheet.cols, 256);
  ASSERT_EQ(sheet.rows, 256);
  // The palm view of the open hand shows the hand covering a plausible share of its tile.
  int hand_pixels = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) hand_pixels += sheet.at<cv::Vec3b>(y, x) != cv::Vec3b(255, 255, 255);
  EXPECT_GT(hand_pixels, 1000);
  EXPECT_LT(hand_pixels, 8000);
  EXPECT_THROW(posture("no_such_posture"), Error);
}

TEST(ModelCli, BuildWritesAGlb) {
  const fs::path dir = temp_dir();
  const std::string out = (dir / "cli.glb").string();
  const std::string cmd = std::string(HANDFORGE_CLI) + " model build --resolution 0.005 --out " +
                          out + " > " + (dir / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_bytes(dir / "log.txt");
  EXPECT_TRUE(fs::exists(out));
  const std::string log = read_bytes(dir / "log.txt");
  EXPECT_NE(log.find("watertight    yes"), std::string::npos) << log;
  const std::string bad = std::string(HANDFORGE_CLI) + " model build --resolution -1 --out " + out +
                          ".bad > /dev/null 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_FALSE(fs::exists(out + ".bad"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace handforge::render
