#include "render/hand/rig_loader.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <numbers>
#include <set>

#include "core/error.h"
#include "core/units.h"
#include "render/hand/default_model.h"
#include "render/hand/gltf_writer.h"
#include "render/hand/skinning.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::render {
namespace {

using handforge::testing::error_of;
using handforge::testing::TempDir;

// The committed third-party rig (assets/third_party/libhand/NOTICE.md).
std::string libhand(const char* file) {
  return std::string(HANDFORGE_SOURCE_DIR) + "/assets/third_party/libhand/" + file;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// ---- the LibHand rig (third-party Collada) ----

TEST(RigLoader, LibHandMapsAllJoints) {
  RigLoadSummary s;
  const HandModel model = load_hand_model(libhand("hand_right.dae"), {}, &s);
  EXPECT_EQ(s.convention, "LibHand");
  // finger5 is the thumb, finger4 the index ... finger1 the little finger.
  EXPECT_EQ(s.joint_node[kWrist], "metacarpals");
  EXPECT_EQ(s.joint_node[kThumbCmc], "finger5joint1");
  EXPECT_EQ(s.joint_node[kThumbIp], "finger5joint3");
  EXPECT_EQ(s.joint_node[kIndexMcp], "finger4joint1");
  EXPECT_EQ(s.joint_node[kMiddlePip], "finger3joint2");
  EXPECT_EQ(s.joint_node[kLittleDip], "finger1joint3");
  for (int f = 0; f < kFingerCount; ++f)
    EXPECT_EQ(s.joint_source[finger_root_joint(f) + 3], "extrapolated");
  // See LibHandOpenPostureOrdersTipsAcrossThePalm for why this file is a left hand.
  EXPECT_EQ(s.side, Side::kLeft);
  EXPECT_EQ(s.side_reason, "bind pose");
  EXPECT_TRUE(s.mirrored_skin);
  EXPECT_GT(s.triangles, 3000);
  EXPECT_EQ(s.rig_bones.size(), 21u);
  // The file's units are arbitrary (a ~3.5-unit hand): scaled to the reference hand length.
  EXPECT_EQ(s.units_reason, "normalised");
  EXPECT_NEAR(s.hand_length, kReferenceHandLength, 1e-9);
  // Helper bones (metacarpal "Bone*", carpals) give their weights to the palm.
  for (size_t i = 0; i < s.unmapped_bones.size(); ++i) EXPECT_EQ(s.unmapped_bone_target[i], 0);
  // Every canonical part is present, and the forearm stub below the wrist.
  std::set<int> parts(model.mesh.vertex_part.begin(), model.mesh.vertex_part.end());
  for (int p = 1; p <= kPartCount; ++p) EXPECT_TRUE(parts.count(p)) << "part " << p;
  EXPECT_EQ(model.mesh.triangle_part.size(), static_cast<size_t>(model.mesh.triangle_count()));
}

// Tips at the zero pose (the rig's bind pose) in the palm frame, for both files.
//
// Both files hold the same mesh-space data, a right hand (thumb x fingers = palmar direction);
// they differ only in the armature and Collada bind-shape matrices, which in hand_right.dae
// mirror y. So hand_right.dae displays (and loads as) a LEFT hand and hand_left.dae a right one:
// the file names are swapped with respect to the geometry (perhaps named after the mirrored
// images of their capture setup). The side found from the bind pose is what the files show.
TEST(RigLoader, LibHandOpenPostureOrdersTipsAcrossThePalm) {
  for (const char* file : {"hand_right.dae", "hand_left.dae"}) {
    RigLoadSummary s;
    const HandModel model = load_hand_model(libhand(file), {}, &s);
    const Side expected = contains(file, "left") ? Side::kRight : Side::kLeft;
    EXPECT_EQ(s.side, expected) << file << " (" << s.side_reason << ")";
    EXPECT_EQ(s.mirrored_skin, expected == Side::kLeft) << file;
    EXPECT_EQ(model.skeleton.side, expected);
    const PosedSkeleton rest = forward_kinematics(model.skeleton, HandPose{});
    // In the model frame the thumb side is +x for a right hand and -x for a left one.
    const double sign = expected == Side::kRight ? 1.0 : -1.0;
    for (int f = 0; f + 1 < kFingerCount; ++f) {
      const double a = sign * rest.joints[finger_root_joint(f) + 3].x();
      const double b = sign * rest.joints[finger_root_joint(f + 1) + 3].x();
      EXPECT_GT(a, b) << file << ": " << finger_name(f) << " tip vs " << finger_name(f + 1);
    }
    // Fingers point along -y, the palm faces -z (fingertips curl to the palm side).
    EXPECT_LT(rest.joints[kMiddleTip].y(), -0.1) << file;
    EXPECT_LT(rest.joints[kMiddleTip].z(), rest.joints[kMiddleMcp].z()) << file;
    // The zero pose reproduces the bind-pose mesh.
    const VerticesF posed = pose_mesh(model, HandPose{});
    EXPECT_LT((posed - model.mesh.vertices).cwiseAbs().maxCoeff(), 1e-5f) << file;
  }
}

TEST(RigLoader, LibHandFingerFlexionMovesOnlyThatFinger) {
  const HandModel model = load_hand_model(libhand("hand_left.dae"));
  const VerticesF rest = pose_mesh(model, HandPose{});
  HandPose pose;
  pose.angles[kIndexMcpFlex] = 45 * kDeg;
  pose.angles[kIndexPipFlex] = 30 * kDeg;
  const VerticesF bent = pose_mesh(model, pose);
  const std::set<int> index_bones = {joint_bone(kIndexMcp), joint_bone(kIndexPip),
                                     joint_bone(kIndexDip)};
  int moved = 0, moved_index_part = 0;
  std::map<int, int> moved_parts;
  for (int v = 0; v < model.mesh.vertex_count(); ++v) {
    float index_weight = 0.f;
    for (int k = 0; k < kMaxInfluences; ++k)
      if (index_bones.count(model.mesh.bone_index(v, k))) index_weight += model.mesh.bone_weight(v, k);
    const float d = (bent.row(v) - rest.row(v)).norm();
    if (index_weight == 0.f) {
      EXPECT_LT(d, 1e-6f) << "vertex " << v << " has no index weight but moved";
      continue;
    }
    if (d > 5e-3f) {
      ++moved;
      const int part = model.mesh.vertex_part[v];
      ++moved_parts[part];
      moved_index_part += part >= bone_part(joint_bone(kIndexMcp)) &&
                          part <= bone_part(joint_bone(kIndexDip));
    }
  }
  EXPECT_GT(moved, 100);
  // Vertices that moved by more than 5 mm are the index finger's (LibHand's own weights spread
  // the index bones into the palm at the knuckle and into the thumb-index web).
  std::string histogram;
  for (const auto& [part, count] : moved_parts)
    histogram += std::string(part_code(part)) + ":" + std::to_string(count) + " ";
  EXPECT_GT(moved_index_part, 0.8 * moved) << histogram;
}

TEST(RigLoader, LibHandBoneMapOverridesAndErrors) {
  TempDir dir;
  const std::string map = dir / "map.json";
  std::ofstream(map) << R"({"wrist": "carpals"})";
  RigLoadSummary s;
  RigLoadOptions options;
  options.bone_map = map;
  load_hand_model(libhand("hand_right.dae"), options, &s);
  EXPECT_EQ(s.joint_node[kWrist], "carpals");
  EXPECT_EQ(s.joint_source[kWrist], "bone map");

  std::ofstream(map) << R"({"index_mcp": "finger9joint1"})";
  std::string e = error_of([&] { load_hand_model(libhand("hand_right.dae"), options); });
  EXPECT_TRUE(contains(e, map) && contains(e, "finger9joint1") && contains(e, "index_mcp")) << e;
  std::ofstream(map) << R"({"index_knuckle": "finger4joint1"})";
  e = error_of([&] { load_hand_model(libhand("hand_right.dae"), options); });
  EXPECT_TRUE(contains(e, map) && contains(e, "unknown canonical joint 'index_knuckle'")) << e;
  std::ofstream(map) << R"({"index_mcp": 3})";
  e = error_of([&] { load_hand_model(libhand("hand_right.dae"), options); });
  EXPECT_TRUE(contains(e, map) && contains(e, "string")) << e;
  std::ofstream(map) << "{broken";
  e = error_of([&] { load_hand_model(libhand("hand_right.dae"), options); });
  EXPECT_TRUE(contains(e, map) && contains(e, "JSON")) << e;

  // An explicit side and unit override the automatic ones.
  RigLoadOptions manual;
  manual.side = Side::kLeft;
  manual.units_scale = 0.05;
  load_hand_model(libhand("hand_right.dae"), manual, &s);
  EXPECT_EQ(s.side, Side::kLeft);
  EXPECT_EQ(s.side_reason, "option");
  EXPECT_EQ(s.units_scale, 0.05);
}

// ---- fixtures written by the tests ----

// A box (8 vertices, 12 triangles) around the segment a-b with half-width r.
void add_box(std::vector<Eigen::Vector3f>& verts, std::vector<Eigen::Vector3i>& tris,
             std::vector<int>& bone, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r,
             int bone_index) {
  const Eigen::Vector3d axis = (b - a).normalized();
  Eigen::Vector3d u = axis.unitOrthogonal() * r, w = axis.cross(u.normalized()) * r;
  const int base = static_cast<int>(verts.size());
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p = (i & 1 ? b : a) + (i & 2 ? u : -u) + (i & 4 ? w : -w);
    verts.push_back(p.cast<float>());
    bone.push_back(bone_index);
  }
  const int faces[12][3] = {{0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}, {0, 1, 3}, {0, 3, 2},
                            {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1}, {2, 3, 7}, {2, 7, 6}};
  for (const auto& f : faces) tris.emplace_back(base + f[0], base + f[1], base + f[2]);
}

// The reference skeleton with one box per bone (weight 1, part = bone + 1) and a forearm box.
HandModel box_model() {
  HandModel model;
  model.skeleton = make_rest_skeleton(HandShape{});
  model.shape = HandShape{};
  model.source = "box fixture";
  const auto j = forward_kinematics(model.skeleton, HandPose{}).joints;
  std::vector<Eigen::Vector3f> verts;
  std::vector<Eigen::Vector3i> tris;
  std::vector<int> bone, part;
  add_box(verts, tris, bone, j[kWrist], j[kMiddleMcp] * 0.9, 0.03, 0);
  part.assign(verts.size(), kPartPalm);
  add_box(verts, tris, bone, Eigen::Vector3d(0, 0.05, 0), Eigen::Vector3d(0, 0.01, 0),
          0.025, 0);
  part.resize(verts.size(), kPartForearm);
  for (int b = 1; b < kBoneCount; ++b) {
    const int joint = bone_joint(b);
    const Eigen::Vector3d a = j[joint], c = j[joint + 1];
    add_box(verts, tris, bone, a + 0.1 * (c - a), a + 0.9 * (c - a), 0.006, b);
    part.resize(verts.size(), bone_part(b));
  }
  HandMesh& m = model.mesh;
  m.vertices.resize(verts.size(), 3);
  m.bone_index.setZero(verts.size(), kMaxInfluences);
  m.bone_weight.setZero(verts.size(), kMaxInfluences);
  for (size_t v = 0; v < verts.size(); ++v) {
    m.vertices.row(v) = verts[v].transpose();
    m.bone_index(v, 0) = static_cast<uint8_t>(bone[v]);
    m.bone_weight(v, 0) = 1.f;
    m.vertex_part.push_back(static_cast<uint8_t>(part[v]));
  }
  m.triangles.resize(tris.size(), 3);
  for (size_t t = 0; t < tris.size(); ++t) m.triangles.row(t) = tris[t].transpose();
  assign_triangle_parts(m);
  model.bind();
  return model;
}

// Index of the vertex of `m` nearest to p.
int nearest(const VerticesF& m, const Eigen::RowVector3f& p) {
  Eigen::Index i;
  (m.rowwise() - p).rowwise().squaredNorm().minCoeff(&i);
  return static_cast<int>(i);
}

TEST(RigLoader, RoundTripThroughGlbKeepsPartsJointsAndPoses) {
  TempDir dir;
  for (const Side side : {Side::kRight, Side::kLeft}) {
    const HandModel original = side == Side::kRight ? box_model() : mirrored(box_model());
    const std::string path = dir / "fixture.glb";
    write_glb(original, path);
    RigLoadSummary s;
    const HandModel loaded = load_hand_model(path, {}, &s);
    EXPECT_TRUE(s.parts_from_colours);
    EXPECT_EQ(s.side, side);
    EXPECT_EQ(s.units_reason, "metres");
    EXPECT_EQ(s.convention, "generic");
    EXPECT_EQ(loaded.mesh.vertex_count(), original.mesh.vertex_count());
    EXPECT_EQ(loaded.mesh.triangle_count(), original.mesh.triangle_count());
    for (int j = 0; j < kJointCount; ++j) EXPECT_EQ(s.joint_node[j], joint_name(j));
    const PosedSkeleton a = forward_kinematics(original.skeleton, HandPose{});
    const PosedSkeleton b = forward_kinematics(loaded.skeleton, HandPose{});
    for (int j = 0; j < kJointCount; ++j)
      EXPECT_LT((a.joints[j] - b.joints[j]).norm(), 1e-5) << joint_name(j);
    // Long-finger articulation retargets exactly (the thumb's rest twist is rebuilt from joints).
    HandPose pose;
    pose.angles[kIndexMcpFlex] = 30 * kDeg;
    pose.angles[kMiddleMcpAbd] = 10 * kDeg;
    pose.angles[kRingPipFlex] = 50 * kDeg;
    pose.angles[kLittleDipFlex] = 20 * kDeg;
    pose.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized());
    pose.translation = Eigen::Vector3d(0.01, 0.02, 0.4);
    const VerticesF pa = pose_mesh(original, pose), pb = pose_mesh(loaded, pose);
    for (int v = 0; v < loaded.mesh.vertex_count(); ++v) {
      const int o = nearest(original.mesh.vertices, loaded.mesh.vertices.row(v));
      ASSERT_LT((original.mesh.vertices.row(o) - loaded.mesh.vertices.row(v)).norm(), 1e-5f);
      EXPECT_EQ(loaded.mesh.vertex_part[v], original.mesh.vertex_part[o]) << "vertex " << v;
      EXPECT_EQ(loaded.mesh.bone_index(v, 0), original.mesh.bone_index(o, 0));
      if (original.mesh.bone_index(o, 0) >= joint_bone(kThumbCmc) &&
          original.mesh.bone_index(o, 0) <= joint_bone(kThumbIp))
        continue;
      EXPECT_LT((pa.row(o) - pb.row(v)).norm(), 1e-4f) << "vertex " << v;
    }
  }
}

// Rewrites the glTF of a .glb written by write_glb the way OpenXR / WebXR hand-tracking exports lay
// out their joints: every joint node a direct child of one armature node (placed `armature` away
// from the wrist), its world transform kept, so the skin and its inverse bind matrices stay valid.
void flatten_joints_under_armature(const std::string& path, const Eigen::Vector3d& armature) {
  std::ifstream in(path, std::ios::binary);
  std::string glb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const auto u32 = [&](size_t at) {
    uint32_t v;
    std::memcpy(&v, glb.data() + at, 4);
    return v;
  };
  const uint32_t json_length = u32(12);
  nlohmann::json gltf = nlohmann::json::parse(glb.substr(20, json_length));
  const std::string bin = glb.substr(20 + json_length);  // the BIN chunk, header included
  nlohmann::json& nodes = gltf["nodes"];
  std::vector<int> parent(nodes.size(), -1);
  for (size_t n = 0; n < nodes.size(); ++n)
    for (const auto& c : nodes[n].value("children", nlohmann::json::array())) parent[c.get<int>()] = static_cast<int>(n);
  const auto local = [&](size_t n) {
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    if (nodes[n].contains("translation"))
      t.translate(Eigen::Vector3d(nodes[n]["translation"][0], nodes[n]["translation"][1], nodes[n]["translation"][2]));
    if (nodes[n].contains("rotation"))
      t.rotate(Eigen::Quaterniond(nodes[n]["rotation"][3], nodes[n]["rotation"][0], nodes[n]["rotation"][1],
                                  nodes[n]["rotation"][2]));
    return t;
  };
  std::vector<Eigen::Affine3d> world(nodes.size());
  std::vector<int> joints;
  for (size_t n = 0; n < nodes.size(); ++n) {
    world[n] = local(n);
    for (int a = parent[n]; a >= 0; a = parent[a]) world[n] = local(a) * world[n];
    if (!nodes[n].contains("mesh")) joints.push_back(static_cast<int>(n));
  }
  const int armature_node = static_cast<int>(nodes.size());
  for (const int n : joints) {
    const Eigen::Affine3d t = Eigen::Translation3d(-armature) * world[n];
    const Eigen::Quaterniond q(t.rotation());
    nodes[n]["translation"] = {t.translation().x(), t.translation().y(), t.translation().z()};
    nodes[n]["rotation"] = {q.x(), q.y(), q.z(), q.w()};
    nodes[n].erase("children");
  }
  nodes.push_back({{"name", "Armature"}, {"translation", {armature.x(), armature.y(), armature.z()}}, {"children", joints}});
  for (auto& scene : gltf["scenes"]) {
    nlohmann::json roots = nlohmann::json::array();
    for (const auto& r : scene["nodes"])
      if (nodes[r.get<int>()].contains("mesh")) roots.push_back(r);
    roots.push_back(armature_node);
    scene["nodes"] = roots;
  }
  std::string text = gltf.dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');
  std::string out = glb.substr(0, 12);
  const uint32_t length = static_cast<uint32_t>(text.size()), total = static_cast<uint32_t>(20 + text.size() + bin.size());
  std::memcpy(out.data() + 8, &total, 4);
  out.append(reinterpret_cast<const char*>(&length), 4);
  out.append("JSON");
  out += text;
  out += bin;
  std::ofstream(path, std::ios::binary) << out;
}

TEST(RigLoader, SiblingJointsOfAnArmatureMapTheWristNode) {
  TempDir dir;
  const std::string path = dir / "openxr_layout.glb";
  write_glb(box_model(), path);
  flatten_joints_under_armature(path, Eigen::Vector3d(0.0, 0.06, 0.0));
  RigLoadSummary s;
  const HandModel loaded = load_hand_model(path, {}, &s);
  EXPECT_EQ(s.joint_node[kWrist], "wrist");
  for (int j = 0; j < kJointCount; ++j) EXPECT_EQ(s.joint_node[j], joint_name(j));
  const PosedSkeleton a = forward_kinematics(box_model().skeleton, HandPose{});
  const PosedSkeleton b = forward_kinematics(loaded.skeleton, HandPose{});
  // Wrist to middle tip: taking the armature, 6 cm off the wrist, for the wrist gets it wrong.
  EXPECT_NEAR(s.hand_length, (a.joints[kMiddleTip] - a.joints[kWrist]).norm(), 1e-6);
  for (int j = 0; j < kJointCount; ++j) EXPECT_LT((a.joints[j] - b.joints[j]).norm(), 1e-5) << joint_name(j);
}

TEST(RigLoader, DefaultModelPathAndSideMirroring) {
  TempDir dir;
  const std::string path = dir / "right.glb";
  write_glb(box_model(), path);
  const HandModel left = load_model_or_default(path, Side::kLeft);
  EXPECT_EQ(left.skeleton.side, Side::kLeft);
  const HandModel right = load_model_or_default(path, Side::kRight);
  EXPECT_EQ(right.skeleton.side, Side::kRight);
  EXPECT_NEAR(left.mesh.vertices(0, 0), -right.mesh.vertices(0, 0), 1e-6f);
  // The environment override picks the file; the built-in default is under the source tree.
  ::setenv("HANDFORGE_MODEL", path.c_str(), 1);
  EXPECT_EQ(default_model_path(), path);
  EXPECT_EQ(load_model_or_default("", Side::kRight).mesh.vertex_count(), right.mesh.vertex_count());
  ::unsetenv("HANDFORGE_MODEL");
  EXPECT_EQ(default_model_path(), std::string(HANDFORGE_SOURCE_DIR) + "/assets/models/default_hand.glb");
}

// A minimal glTF (JSON with an embedded buffer): one triangle skinned to a chain of joints.
void write_chain_gltf(const std::string& path, const std::vector<std::string>& joint_names) {
  std::vector<float> data = {0, 0, 0, 0.01f, 0, 0, 0, 0.01f, 0};  // POSITION
  const size_t n = joint_names.size();
  std::vector<uint8_t> bytes(reinterpret_cast<uint8_t*>(data.data()),
                             reinterpret_cast<uint8_t*>(data.data()) + 36);
  for (int v = 0; v < 3; ++v) bytes.insert(bytes.end(), {0, 0, 0, 0});  // JOINTS_0
  std::vector<float> w = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};          // WEIGHTS_0
  bytes.insert(bytes.end(), reinterpret_cast<uint8_t*>(w.data()),
               reinterpret_cast<uint8_t*>(w.data()) + 48);
  for (size_t j = 0; j < n; ++j) {  // inverse bind: translation -(0, -0.02 j, 0)
    std::vector<float> m = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0.02f * j, 0, 1};
    bytes.insert(bytes.end(), reinterpret_cast<uint8_t*>(m.data()),
                 reinterpret_cast<uint8_t*>(m.data()) + 64);
  }
  static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string enc;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t v = bytes[i] << 16 | (i + 1 < bytes.size() ? bytes[i + 1] << 8 : 0) |
                       (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    enc += b64[v >> 18 & 63];
    enc += b64[v >> 12 & 63];
    enc += i + 1 < bytes.size() ? b64[v >> 6 & 63] : '=';
    enc += i + 2 < bytes.size() ? b64[v & 63] : '=';
  }
  nlohmann::json g;
  g["asset"] = {{"version", "2.0"}};
  g["buffers"] = {{{"byteLength", bytes.size()},
                   {"uri", "data:application/octet-stream;base64," + enc}}};
  g["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                      {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 12}},
                      {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 48}},
                      {{"buffer", 0}, {"byteOffset", 96}, {"byteLength", 64 * n}}};
  g["accessors"] = {
      {{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
       {"min", {0, 0, 0}}, {"max", {0.01, 0.01, 0}}},
      {{"bufferView", 1}, {"componentType", 5121}, {"count", 3}, {"type", "VEC4"}},
      {{"bufferView", 2}, {"componentType", 5126}, {"count", 3}, {"type", "VEC4"}},
      {{"bufferView", 3}, {"componentType", 5126}, {"count", n}, {"type", "MAT4"}}};
  nlohmann::json nodes = nlohmann::json::array(), joints = nlohmann::json::array();
  for (size_t j = 0; j < n; ++j) {
    nlohmann::json node = {{"name", joint_names[j]}, {"translation", {0, j ? -0.02 : 0.0, 0}}};
    if (j + 1 < n) node["children"] = {j + 1};
    nodes.push_back(node);
    joints.push_back(j);
  }
  nodes.push_back({{"name", "mesh"}, {"mesh", 0}, {"skin", 0}});
  g["nodes"] = nodes;
  g["skins"] = {{{"joints", joints}, {"inverseBindMatrices", 3}}};
  const nlohmann::json attributes = {{"POSITION", 0}, {"JOINTS_0", 1}, {"WEIGHTS_0", 2}};
  nlohmann::json primitive;
  primitive["attributes"] = attributes;
  nlohmann::json mesh;
  mesh["primitives"] = nlohmann::json::array({primitive});
  g["meshes"] = nlohmann::json::array({mesh});
  g["scenes"] = {{{"nodes", {0, n}}}};
  g["scene"] = 0;
  std::ofstream(path) << g.dump();
}

TEST(RigLoader, ClearErrors) {
  TempDir dir;
  std::string e = error_of([&] { load_hand_model(dir / "absent.glb"); });
  EXPECT_TRUE(contains(e, dir / "absent.glb") && contains(e, "not found")) << e;

  std::ofstream(dir / "garbage.gltf") << "{ this is not glTF";
  e = error_of([&] { load_hand_model(dir / "garbage.gltf"); });
  EXPECT_TRUE(contains(e, dir / "garbage.gltf") && contains(e, "the glTF JSON does not parse")) << e;
  EXPECT_FALSE(contains(e, "\n")) << e;

  std::ofstream(dir / "tetra.obj") << "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\n"
                                      "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  e = error_of([&] { load_hand_model(dir / "tetra.obj"); });
  EXPECT_TRUE(contains(e, dir / "tetra.obj") && contains(e, "no bones")) << e;

  std::ofstream(dir / "points.obj") << "v 0 0 0\nv 0.1 0 0\np 1 2\n";
  e = error_of([&] { load_hand_model(dir / "points.obj"); });
  EXPECT_TRUE(contains(e, dir / "points.obj")) << e;

  // A skinned chain that is no hand: the joints it cannot map are listed.
  write_chain_gltf(dir / "chain.gltf", {"spine", "neck", "head"});
  e = error_of([&] { load_hand_model(dir / "chain.gltf"); });
  EXPECT_TRUE(contains(e, dir / "chain.gltf") && contains(e, "unmapped") &&
              contains(e, "wrist") && contains(e, "little_dip"))
      << e;
  // A skin weight naming a vertex past its mesh (a fuzzer's input, fuzz/findings/README.md).
  const std::string weights = std::string(HANDFORGE_SOURCE_DIR) + "/fuzz/findings/rig-weight-vertex-out-of-range.glb";
  e = error_of([&] { load_hand_model(weights); });
  EXPECT_TRUE(contains(e, weights) && contains(e, "expected a finite weight of one of the mesh's")) << e;
  EXPECT_FALSE(contains(e, "\n")) << e;
  RigLoadOptions bad;
  bad.units_scale = -1;
  e = error_of([&] { load_hand_model(dir / "chain.gltf", bad); });
  EXPECT_TRUE(contains(e, "units_scale")) << e;
}

// ---- CLI ----

TEST(RigLoaderCli, ModelInfo) {
  TempDir dir;
  const std::string path = dir / "box.glb";
  write_glb(box_model(), path);
  auto r = handforge::testing::run_cli("model info " + path);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "index_mcp")) << r.out;
  EXPECT_TRUE(contains(r.out, "hand length")) << r.out;
  r = handforge::testing::run_cli("model info " + path + " --json --side left");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["side"], "left");
  EXPECT_EQ(j["triangles"], box_model().mesh.triangle_count());
  EXPECT_EQ(j["joints"]["middle_tip"]["node"], "middle_tip");
  EXPECT_TRUE(j["unmapped_joints"].empty());
  EXPECT_NEAR(j["hand_length_m"].get<double>(), kReferenceHandLength, 1e-3);
  r = handforge::testing::run_cli("model info " + dir / "absent.glb");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.error_is_one_line()) << r.err;
  EXPECT_TRUE(contains(r.err, "absent.glb")) << r.err;
}

}  // namespace
}  // namespace handforge::render
