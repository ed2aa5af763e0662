#include "render/hand/gltf_writer.h"

#include <cstring>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "render/hand/gltf_structure.h"
#include "render/hand/part_palette.h"

namespace handforge::render {
namespace {

using nlohmann::json;

// glTF constants (glTF 2.0 spec §3.6, §5).
constexpr int kFloat = 5126, kUnsignedByte = 5121, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

class BinaryBuilder {
 public:
  // Appends raw bytes as a new buffer view (4-byte aligned) and returns its index.
  int add_view(const void* data, size_t bytes, int target, json& gltf) {
    while (bin_.size() % 4) bin_.push_back(0);
    const size_t offset = bin_.size();
    bin_.resize(offset + bytes);
    std::memcpy(bin_.data() + offset, data, bytes);
    json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
    if (target) view["target"] = target;
    gltf["bufferViews"].push_back(view);
    return static_cast<int>(gltf["bufferViews"].size()) - 1;
  }
  std::vector<uint8_t>& bytes() { return bin_; }

 private:
  std::vector<uint8_t> bin_;
};

int add_accessor(json& gltf, int view, int component, size_t count, const char* type,
                 bool normalized = false) {
  json a = {{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}};
  if (normalized) a["normalized"] = true;
  gltf["accessors"].push_back(a);
  return static_cast<int>(gltf["accessors"].size()) - 1;
}

void validate_model(const HandModel& model, const std::string& path) {
  const HandMesh& m = model.mesh;
  const auto nv = m.vertices.rows();
  if (nv == 0 || m.triangles.rows() == 0) throw Error(path + ": model has no triangles to write");
  if (m.bone_index.rows() != nv || m.bone_weight.rows() != nv ||
      static_cast<Eigen::Index>(m.vertex_part.size()) != nv)
    throw Error(path + ": model arrays disagree: " + std::to_string(nv) + " vertices but " +
                std::to_string(m.bone_index.rows()) + " bone index rows, " +
                std::to_string(m.bone_weight.rows()) + " weight rows, " +
                std::to_string(m.vertex_part.size()) + " vertex parts");
  for (Eigen::Index i = 0; i < m.triangles.size(); ++i)
    if (m.triangles.data()[i] < 0 || m.triangles.data()[i] >= nv)
      throw Error(path + ": triangle index " + std::to_string(m.triangles.data()[i]) +
                  ", expected 0 .. " + std::to_string(nv - 1));
  for (Eigen::Index i = 0; i < m.bone_index.size(); ++i)
    if (m.bone_index.data()[i] >= kBoneCount)
      throw Error(path + ": bone index " + std::to_string(m.bone_index.data()[i]) +
                  ", expected 0 .. 15");
  for (uint8_t p : m.vertex_part)
    if (p < 1 || p > kPartCount)
      throw Error(path + ": vertex part " + std::to_string(p) + ", expected 1 .. 17");
}

std::vector<float> vertex_normals(const HandMesh& m) {
  std::vector<Eigen::Vector3d> n(m.vertices.rows(), Eigen::Vector3d::Zero());
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    const Eigen::Vector3d a = m.vertices.row(m.triangles(t, 0)).cast<double>().transpose();
    const Eigen::Vector3d b = m.vertices.row(m.triangles(t, 1)).cast<double>().transpose();
    const Eigen::Vector3d c = m.vertices.row(m.triangles(t, 2)).cast<double>().transpose();
    const Eigen::Vector3d area_normal = (b - a).cross(c - a);  // |.| = 2 x area
    for (int k = 0; k < 3; ++k) n[m.triangles(t, k)] += area_normal;
  }
  std::vector<float> out;
  out.reserve(n.size() * 3);
  for (const auto& v : n) {
    const Eigen::Vector3d u = v.norm() > 0.0 ? v.normalized() : Eigen::Vector3d::UnitZ();
    for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(u[k]));
  }
  return out;
}

json trs(const Eigen::Isometry3d& local) {
  const Eigen::Quaterniond q(local.rotation());
  const Eigen::Vector3d t = local.translation();
  return {{"translation", {t.x(), t.y(), t.z()}}, {"rotation", {q.x(), q.y(), q.z(), q.w()}}};
}

// Accessor indices of the mesh primitive's attributes and indices.
struct PrimitiveAccessors {
  int position, normal, joints, weights, colour, index;
};

std::vector<uint8_t> part_colours(const HandMesh& m) {
  std::vector<uint8_t> colours(m.vertex_part.size() * 4);
  for (size_t v = 0; v < m.vertex_part.size(); ++v) {
    const Rgb8 c = kPartPalette[m.vertex_part[v]];
    colours[4 * v] = c.r;
    colours[4 * v + 1] = c.g;
    colours[4 * v + 2] = c.b;
    colours[4 * v + 3] = 255;
  }
  return colours;
}

PrimitiveAccessors add_primitive_data(const HandMesh& m, BinaryBuilder& bin, json& gltf) {
  const size_t nv = static_cast<size_t>(m.vertices.rows());
  const size_t nf = static_cast<size_t>(m.triangles.rows());
  PrimitiveAccessors a;
  // POSITION with its bounds (required by the spec).
  Eigen::Vector3f lo = m.vertices.colwise().minCoeff(), hi = m.vertices.colwise().maxCoeff();
  a.position = add_accessor(
      gltf, bin.add_view(m.vertices.data(), nv * 3 * sizeof(float), kArrayBuffer, gltf), kFloat,
      nv, "VEC3");
  gltf["accessors"][a.position]["min"] = {lo.x(), lo.y(), lo.z()};
  gltf["accessors"][a.position]["max"] = {hi.x(), hi.y(), hi.z()};
  const std::vector<float> normals = vertex_normals(m);
  a.normal = add_accessor(
      gltf, bin.add_view(normals.data(), normals.size() * sizeof(float), kArrayBuffer, gltf),
      kFloat, nv, "VEC3");
  a.joints = add_accessor(
      gltf, bin.add_view(m.bone_index.data(), nv * 4, kArrayBuffer, gltf), kUnsignedByte, nv,
      "VEC4");
  a.weights = add_accessor(
      gltf, bin.add_view(m.bone_weight.data(), nv * 4 * sizeof(float), kArrayBuffer, gltf), kFloat,
      nv, "VEC4");
  const std::vector<uint8_t> colours = part_colours(m);
  a.colour = add_accessor(
      gltf, bin.add_view(colours.data(), colours.size(), kArrayBuffer, gltf), kUnsignedByte, nv,
      "VEC4", true);
  std::vector<uint32_t> indices(nf * 3);
  for (size_t i = 0; i < nf * 3; ++i) indices[i] = static_cast<uint32_t>(m.triangles.data()[i]);
  a.index = add_accessor(
      gltf, bin.add_view(indices.data(), indices.size() * 4, kElementArrayBuffer, gltf),
      kUnsignedInt, nf * 3, "SCALAR");
  return a;
}

// The inverse joint world transforms at bind (`rest`), one per bone.
int add_inverse_bind_matrices(const PosedSkeleton& rest, BinaryBuilder& bin, json& gltf) {
  std::vector<float> ibm;
  ibm.reserve(kBoneCount * 16);
  for (int b = 0; b < kBoneCount; ++b) {
    const Eigen::Matrix4f inv = rest.frames[bone_joint(b)].inverse().matrix().cast<float>();
    for (int k = 0; k < 16; ++k) ibm.push_back(inv.data()[k]);  // column-major, as glTF
  }
  return add_accessor(gltf, bin.add_view(ibm.data(), ibm.size() * sizeof(float), 0, gltf), kFloat,
                      kBoneCount, "MAT4");
}

// Nodes of the skeleton: bones 0..15, fingertips 16..20, at the rigid joint frames of `rest`.
json skeleton_nodes(const PosedSkeleton& rest) {
  json nodes = json::array();
  std::array<int, kJointCount> node_of_joint;
  node_of_joint.fill(-1);
  for (int b = 0; b < kBoneCount; ++b) node_of_joint[bone_joint(b)] = b;
  for (int f = 0; f < kFingerCount; ++f) node_of_joint[finger_root_joint(f) + 3] = kBoneCount + f;
  std::vector<int> joint_of_node(kBoneCount + kFingerCount);
  for (int j = 0; j < kJointCount; ++j) joint_of_node[node_of_joint[j]] = j;
  for (int node = 0; node < kBoneCount + kFingerCount; ++node) {
    const int j = joint_of_node[node];
    const int parent = joint_parent(j);
    const Eigen::Isometry3d local =
        parent < 0 ? rest.frames[j] : Eigen::Isometry3d(rest.frames[parent].inverse() * rest.frames[j]);
    json n = trs(local);
    n["name"] = std::string(joint_name(j));
    json children = json::array();
    for (int c = 0; c < kJointCount; ++c)
      if (joint_parent(c) == j) children.push_back(node_of_joint[c]);
    if (!children.empty()) n["children"] = children;
    nodes.push_back(n);
  }
  return nodes;
}

// Nodes, skin, material, mesh and scene (gltf_writer.h "Layout").
void add_scene(const PosedSkeleton& rest, Side side, const PrimitiveAccessors& a, int inverse_bind,
               json& gltf) {
  json nodes = skeleton_nodes(rest);
  const int mesh_node = static_cast<int>(nodes.size());
  // The mesh node names the side, which the rig loader reads back (rig_loader.cpp).
  nodes.push_back({{"name", side == Side::kLeft ? "left_hand" : "right_hand"}, {"mesh", 0}, {"skin", 0}});
  gltf["nodes"] = nodes;
  json skin_joints = json::array();
  for (int b = 0; b < kBoneCount; ++b) skin_joints.push_back(b);
  gltf["skins"] = json::array({{{"name", "hand_skeleton"}, {"joints", skin_joints},
                                {"inverseBindMatrices", inverse_bind}, {"skeleton", 0}}});
  gltf["materials"] = json::array({{{"name", "skin_parts"},
                                    {"pbrMetallicRoughness",
                                     {{"baseColorFactor", {1.0, 1.0, 1.0, 1.0}},
                                      {"metallicFactor", 0.0},
                                      {"roughnessFactor", 0.8}}}}});
  gltf["meshes"] = json::array(
      {{{"name", "hand"},
        {"primitives", json::array({{{"attributes",
                                      {{"POSITION", a.position}, {"NORMAL", a.normal},
                                       {"JOINTS_0", a.joints}, {"WEIGHTS_0", a.weights},
                                       {"COLOR_0", a.colour}}},
                                     {"indices", a.index}, {"material", 0}, {"mode", 4}}})},
        {"extras", {{"side", side == Side::kRight ? "right" : "left"},
                    {"part_encoding", "COLOR_0 rgb = handforge part palette colour of part 1..17"}}}}});
  gltf["scenes"] = json::array({{{"nodes", {mesh_node, 0}}}});
  gltf["scene"] = 0;
}

std::string u32_bytes(uint32_t v) {  // glb is little-endian, as is every platform we build on
  return std::string(reinterpret_cast<const char*>(&v), 4);
}

// The glb container (glTF 2.0 spec §4.4): header, JSON chunk padded with spaces, BIN chunk padded
// with zeros.
void write_container(json& gltf, std::vector<uint8_t>& data, const std::string& path) {
  while (data.size() % 4) data.push_back(0);
  gltf["buffers"].push_back({{"byteLength", data.size()}});
  std::string text = gltf.dump();
  while (text.size() % 4) text.push_back(' ');
  const uint32_t total = 12 + 8 + static_cast<uint32_t>(text.size()) + 8 +
                         static_cast<uint32_t>(data.size());
  const std::string header = u32_bytes(kGlbMagic) + u32_bytes(2) + u32_bytes(total) +
                             u32_bytes(static_cast<uint32_t>(text.size())) + u32_bytes(kGlbChunkJson);
  const std::string bin_header = u32_bytes(static_cast<uint32_t>(data.size())) + u32_bytes(kGlbChunkBin);
  write_file_atomic(path, {header, text, bin_header,
                           std::string_view(reinterpret_cast<const char*>(data.data()), data.size())});
}

}  // namespace

void write_glb(const HandModel& model, const std::string& path) {
  validate_model(model, path);
  json gltf;
  gltf["asset"] = {{"version", "2.0"}, {"generator", "handforge"}};
  gltf["buffers"] = json::array();
  gltf["bufferViews"] = json::array();
  gltf["accessors"] = json::array();
  BinaryBuilder bin;
  const PrimitiveAccessors primitive = add_primitive_data(model.mesh, bin, gltf);
  // Skeleton: rigid joint frames of the bind skeleton at the zero pose.
  const PosedSkeleton rest = forward_kinematics(model.skeleton, HandPose{});
  const int inverse_bind = add_inverse_bind_matrices(rest, bin, gltf);
  add_scene(rest, model.skeleton.side, primitive, inverse_bind, gltf);
  write_container(gltf, bin.bytes(), path);
}

}  // namespace handforge::render
