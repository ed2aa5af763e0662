#include "render/hand/rig_loader.h"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "core/checked_file.h"
#include "core/error.h"
#include "render/hand/gltf_structure.h"
#include "render/hand/part_palette.h"

namespace handforge::render {
namespace {

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector3d;

// Hand lengths (m) accepted as plausible when guessing the file's unit; outside, the rig is scaled
// to the reference hand (shape.h).
constexpr double kPlausibleLength[2] = {0.10, 0.30};
// Palm-dominated vertices this far below the wrist (fraction of the hand length) are forearm.
constexpr double kForearmBelow = 0.05;
// Distal / middle phalanx length (thumb: distal / proximal), Buchholz et al. 1992 (kinematics.cpp),
// for a tip that has neither a node nor skinned vertices.
constexpr double kDistalRatio[kFingerCount] = {0.158 / 0.196, 0.097 / 0.143, 0.108 / 0.170,
                                               0.107 / 0.165, 0.093 / 0.117};
// |mean curl| (cosine) below which the bind pose does not tell the side.
constexpr double kSideCurlThreshold = 0.05;

Matrix4d to_eigen(const aiMatrix4x4& m) {
  Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return e;
}

Vector3d apply(const Matrix4d& m, const aiVector3D& v) {
  return (m * Eigen::Vector4d(v.x, v.y, v.z, 1.0)).head<3>();
}

struct SceneNode {
  const aiNode* node;
  int parent;
  std::string name;  // unique
  Matrix4d local, global;
  std::optional<Matrix4d> bind;  // bind-pose global transform
  bool skin_bone = false;
};

// The node list of the scene in depth-first order, with unique names.
std::vector<SceneNode> flatten(const aiScene* scene) {
  std::vector<SceneNode> out;
  std::unordered_map<std::string, int> seen;
  std::function<void(const aiNode*, int)> walk = [&](const aiNode* n, int parent) {
    std::string name = n->mName.C_Str();
    if (name.empty()) name = "node" + std::to_string(out.size());
    if (int& count = seen[name]; count++ > 0) name.append("#").append(std::to_string(count));
    SceneNode s{n, parent, name, to_eigen(n->mTransformation), Matrix4d::Identity(), {}, false};
    s.global = parent < 0 ? s.local : Matrix4d(out[parent].global * s.local);
    out.push_back(s);
    const int self = static_cast<int>(out.size()) - 1;
    for (unsigned c = 0; c < n->mNumChildren; ++c) walk(n->mChildren[c], self);
  };
  walk(scene->mRootNode, -1);
  return out;
}

struct MeshInstance {
  const aiMesh* mesh;
  int node;
};

// The side named by the nodes that carry the meshes (e.g. "left_hand"), when they agree.
std::optional<Side> side_of_mesh_nodes(const std::vector<SceneNode>& nodes,
                                       const std::vector<MeshInstance>& meshes) {
  std::optional<Side> side;
  for (const MeshInstance& m : meshes) {
    const auto s = side_from_name(nodes[m.node].name);
    if (!s || (side && *side != *s)) return std::nullopt;
    side = s;
  }
  return side;
}

std::vector<MeshInstance> mesh_instances(const aiScene* scene, const std::vector<SceneNode>& nodes) {
  std::vector<MeshInstance> out;
  for (int i = 0; i < (int)nodes.size(); ++i)
    for (unsigned k = 0; k < nodes[i].node->mNumMeshes; ++k)
      out.push_back({scene->mMeshes[nodes[i].node->mMeshes[k]], i});
  return out;
}

// Bind-pose global transforms: bones from their offset matrices (inverse bind, mesh space) and the
// mesh node; other nodes from a bound child (ancestors of bones) or a bound parent (end nodes);
// the rest at their current transform.
void compute_bind(std::vector<SceneNode>& nodes, const std::vector<MeshInstance>& meshes,
                  const std::unordered_map<std::string, int>& by_name, const std::string& path) {
  for (const auto& mi : meshes)
    for (unsigned b = 0; b < mi.mesh->mNumBones; ++b) {
      const aiBone* bone = mi.mesh->mBones[b];
      const auto it = by_name.find(bone->mName.C_Str());
      if (it == by_name.end())
        throw Error(path + ": bone '" + bone->mName.C_Str() + "' has no node in the scene");
      // append_weights indexes vertices by these ids: one past the mesh would write out of bounds.
      for (unsigned k = 0; k < bone->mNumWeights; ++k)
        if (bone->mWeights[k].mVertexId >= mi.mesh->mNumVertices || !std::isfinite(bone->mWeights[k].mWeight))
          throw Error(path + ": bone '" + bone->mName.C_Str() + "' weights vertex " +
                      std::to_string(bone->mWeights[k].mVertexId) + " by " + std::to_string(bone->mWeights[k].mWeight) +
                      ", expected a finite weight of one of the mesh's " + std::to_string(mi.mesh->mNumVertices) +
                      " vertices");
      SceneNode& n = nodes[it->second];
      n.skin_bone = true;
      if (!n.bind) n.bind = Matrix4d(nodes[mi.node].global * to_eigen(bone->mOffsetMatrix).inverse());
    }
  // Bottom-up (children come after their parents in `nodes`): a parent without a bind takes it from its first bound child.
  for (int i = static_cast<int>(nodes.size()) - 1; i >= 0; --i) {
    const int p = nodes[i].parent;
    if (p >= 0 && nodes[i].bind && !nodes[p].bind)
      nodes[p].bind = Matrix4d(*nodes[i].bind * nodes[i].local.inverse());
  }
  for (auto& n : nodes) {
    if (n.bind) continue;
    n.bind = n.parent >= 0 && nodes[n.parent].bind ? Matrix4d(*nodes[n.parent].bind * n.local)
                                                    : n.global;
  }
}

// The palm axes of a hand as a right hand's: y from the middle MCP to the wrist, x across the
// knuckles (little -> index), z = x cross y the back of the hand.
struct PalmAxes {
  Vector3d x_right, y;
  Vector3d z_right() const { return x_right.cross(y); }
  // Columns x, y, z of the palm frame of a `side` hand (x mirrored for a left one).
  Matrix3d frame(Side side) const {
    const Vector3d x = side == Side::kRight ? x_right : Vector3d(-x_right);
    Matrix3d f;
    f << x, y, x.cross(y);
    return f;
  }
};

PalmAxes palm_axes(const std::array<Vector3d, kJointCount>& j) {
  const Vector3d y = (j[kWrist] - j[kMiddleMcp]).normalized();
  Vector3d x = j[kIndexMcp] - j[kLittleMcp];
  x = (x - x.dot(y) * y).normalized();
  return {x, y};
}

// Palm frame of the reference right hand in the model frame.
const Matrix3d& reference_palm_frame() {
  static const Matrix3d f =
      palm_axes(forward_kinematics(make_rest_skeleton(HandShape{}), HandPose{}).joints).frame(Side::kRight);
  return f;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}


// ---- read ----------------------------------------------------------------------------------------

const aiScene* read_scene(Assimp::Importer& importer, const std::string& path) {
  // Welding: drop the attributes that split vertices at seams (normals, UVs, tangents) so that
  // the merged mesh is as closed as the source surface; keep colours (parts) and weights.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TEXCOORDS |
                                                          aiComponent_TANGENTS_AND_BITANGENTS);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_RemoveComponent | aiProcess_Triangulate | aiProcess_SortByPType |
                aiProcess_JoinIdenticalVertices | aiProcess_ValidateDataStructure);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    std::string why = importer.GetErrorString();
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw Error(path + ": cannot read as a 3D model (assimp: " +
                (why.empty() ? std::string("incomplete scene") : why) + ")");
  }
  return scene;
}

void require_skinned_triangles(const std::vector<MeshInstance>& meshes, const std::string& path) {
  int bone_count = 0;
  size_t triangle_total = 0;
  for (const auto& mi : meshes) {
    bone_count += static_cast<int>(mi.mesh->mNumBones);
    for (unsigned f = 0; f < mi.mesh->mNumFaces; ++f)
      triangle_total += mi.mesh->mFaces[f].mNumIndices == 3;
  }
  if (meshes.empty() || triangle_total == 0)
    throw Error(path + ": the model has no triangle mesh");
  if (bone_count == 0)
    throw Error(path + ": the model has no bones (expected a skinned hand mesh with an armature)");
}

// The scene's nodes at their bind pose and the meshes hanging from them.
struct RigScene {
  std::vector<SceneNode> nodes;
  std::unordered_map<std::string, int> by_name;  // assimp name -> first node of that name
  std::vector<MeshInstance> meshes;
  bool mirror = false;  // the file displays its mesh mirrored (displays_mirrored)
  // Applied to every mesh-space position: the displayed hand.
  Vector3d reflect() const { return mirror ? Vector3d(-1, 1, 1) : Vector3d(1, 1, 1); }
};

// A file may display its mesh mirrored: skinning matrices G_bone * offset with a negative
// determinant (relative to the mesh node), e.g. a mirroring armature or Collada bind-shape
// matrix (the NYU ModelFit LibHand files differ only by such a mirror). The model is the hand
// as displayed, so then the mesh-space geometry is mirrored (x -> -x) and the winding flipped.
bool displays_mirrored(const RigScene& rs) {
  int negative = 0, total = 0;
  for (const auto& mi : rs.meshes)
    for (unsigned b = 0; b < mi.mesh->mNumBones; ++b) {
      const aiBone* bone = mi.mesh->mBones[b];
      const Matrix4d skin = rs.nodes[rs.by_name.at(bone->mName.C_Str())].global *
                            to_eigen(bone->mOffsetMatrix);
      negative += skin.topLeftCorner<3, 3>().determinant() *
                      rs.nodes[mi.node].global.topLeftCorner<3, 3>().determinant() < 0.0;
      ++total;
    }
  return 2 * negative > total;
}

RigScene rig_scene_of(const aiScene* scene, const std::string& path) {
  RigScene rs;
  rs.nodes = flatten(scene);
  for (int i = 0; i < (int)rs.nodes.size(); ++i) rs.by_name.emplace(rs.nodes[i].node->mName.C_Str(), i);
  rs.meshes = mesh_instances(scene, rs.nodes);
  require_skinned_triangles(rs.meshes, path);
  compute_bind(rs.nodes, rs.meshes, rs.by_name, path);
  rs.mirror = displays_mirrored(rs);
  return rs;
}

// ---- map bones -----------------------------------------------------------------------------------

std::vector<RigNode> rig_nodes_of(const RigScene& rs) {
  std::vector<RigNode> rig(rs.nodes.size());
  for (size_t i = 0; i < rs.nodes.size(); ++i) {
    const SceneNode& n = rs.nodes[i];
    rig[i].name = n.name;
    rig[i].parent = n.parent < 0 ? "" : rs.nodes[n.parent].name;
    rig[i].position = rs.reflect().cwiseProduct(n.bind->block<3, 1>(0, 3));
    rig[i].skin_bone = n.skin_bone;
  }
  return rig;
}

// map_bones() on the rig, its errors naming the bone map file or the model; every joint but the
// tips (which extrapolated_tip() supplies) must be mapped.
BoneMapping map_rig_bones(const std::vector<RigNode>& rig, const RigLoadOptions& options,
                          const std::string& path) {
  std::map<std::string, std::string> bone_map;
  if (!options.bone_map.empty()) bone_map = read_bone_map(options.bone_map);
  BoneMapping mapping;
  try {
    mapping = map_bones(rig, bone_map, options.side);
  } catch (const Error& e) {
    std::string msg = e.what();
    const std::string prefix = "bone map: ";
    if (msg.rfind(prefix, 0) == 0)
      throw Error(options.bone_map + ": " + msg.substr(prefix.size()) + " (" + path + ")");
    throw Error(path + ": " + msg);
  }
  std::vector<std::string> missing;
  for (int j : mapping.unmapped_joints())
    if (joint_index_in_finger(j) != 3) missing.emplace_back(joint_name(j));
  if (!missing.empty())
    throw Error(path + ": joints left unmapped: " + joined(missing) +
                " (name them in a bone map: canonical joint name -> rig bone name)");
  return mapping;
}

// Per scene node: the canonical joint at it (-1: none) and the canonical bone it drives.
struct NodeBones {
  std::vector<int> joint, bone;
};

// Canonical bone of each node: that of its own or its nearest mapped ancestor's joint (a node at
// a tip drives the finger's last bone); nodes above the wrist drive the palm.
NodeBones node_bones_of(const std::vector<SceneNode>& nodes, const BoneMapping& mapping) {
  NodeBones nb{std::vector<int>(nodes.size(), -1), std::vector<int>(nodes.size(), 0)};
  for (int j = 0; j < kJointCount; ++j)
    if (mapping.node[j] >= 0) nb.joint[mapping.node[j]] = j;
  for (size_t i = 0; i < nodes.size(); ++i) {  // parents come first
    const int j = nb.joint[i];
    if (j >= 0) nb.bone[i] = joint_index_in_finger(j) == 3 ? joint_bone(j - 1) : joint_bone(j);
    else nb.bone[i] = nodes[i].parent >= 0 ? nb.bone[nodes[i].parent] : 0;
  }
  return nb;
}

// ---- merge meshes (file units, bind pose, scene frame) -------------------------------------------

struct MergedMesh {
  std::vector<Vector3d> verts;
  std::vector<std::array<int, 3>> tris;
  std::vector<std::array<float, kBoneCount>> weights;  // per canonical bone
  std::vector<int> colour_part;
  bool colours = true;  // every vertex so far has a palette colour (colour_part is valid)

  int dominant_bone(int v) const {
    return static_cast<int>(std::max_element(weights[v].begin(), weights[v].end()) -
                            weights[v].begin());
  }
};

void append_geometry(const RigScene& rs, const MeshInstance& mi, MergedMesh& out) {
  const aiMesh* mesh = mi.mesh;
  const int base = static_cast<int>(out.verts.size());
  for (unsigned v = 0; v < mesh->mNumVertices; ++v)
    out.verts.push_back(rs.reflect().cwiseProduct(apply(rs.nodes[mi.node].global, mesh->mVertices[v])));
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    const aiFace& face = mesh->mFaces[f];
    if (face.mNumIndices != 3) continue;
    const int b = rs.mirror ? 2 : 1, c = rs.mirror ? 1 : 2;
    out.tris.push_back({base + (int)face.mIndices[0], base + (int)face.mIndices[b],
                        base + (int)face.mIndices[c]});
  }
}

// Rig bone weights summed onto the canonical bones; unweighted vertices (or an unskinned mesh)
// follow the node the mesh hangs from.
void append_weights(const RigScene& rs, const MeshInstance& mi, const std::vector<int>& node_bone,
                    int base, MergedMesh& out) {
  const aiMesh* mesh = mi.mesh;
  out.weights.resize(out.verts.size(), std::array<float, kBoneCount>{});
  for (unsigned b = 0; b < mesh->mNumBones; ++b) {
    const aiBone* bone = mesh->mBones[b];
    const int cb = node_bone[rs.by_name.at(bone->mName.C_Str())];
    for (unsigned k = 0; k < bone->mNumWeights; ++k)
      out.weights[base + bone->mWeights[k].mVertexId][cb] += bone->mWeights[k].mWeight;
  }
  for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
    auto& w = out.weights[base + v];
    float sum = 0.f;
    for (float x : w) sum += x;
    if (!(sum > 0.f)) w[node_bone[mi.node]] = 1.f;
  }
}

// Parts from COLOR_0 while every vertex so far has a palette colour (part_palette.h).
void append_colour_parts(const aiMesh* mesh, MergedMesh& out) {
  out.colours = out.colours && mesh->HasVertexColors(0);
  for (unsigned v = 0; v < mesh->mNumVertices && out.colours; ++v) {
    const aiColor4D& c = mesh->mColors[0][v];
    auto q = [](float x) { return static_cast<uint8_t>(std::clamp(std::lround(x * 255.f), 0L, 255L)); };
    const int part = part_from_colour(Rgb8{q(c.r), q(c.g), q(c.b)});
    if (part < 1) out.colours = false;
    out.colour_part.push_back(part);
  }
}

MergedMesh merge_meshes(const RigScene& rs, const std::vector<int>& node_bone) {
  MergedMesh out;
  for (const auto& mi : rs.meshes) {
    const int base = static_cast<int>(out.verts.size());
    append_geometry(rs, mi, out);
    append_weights(rs, mi, node_bone, base, out);
    append_colour_parts(mi.mesh, out);
  }
  return out;
}

// ---- joints (file units) and extrapolated tips ---------------------------------------------------

struct RigJoints {
  std::array<Vector3d, kJointCount> position;
  std::array<bool, kJointCount> extrapolated{};
};

// A tip without a node (rig_loader.h "Tips"): along the direction from the last joint to the
// centroid of the vertices its bone dominates, as far as the farthest of them; with none, along the
// last bone's parent direction by the distal/middle phalanx ratio.
Vector3d extrapolated_tip(int finger, const std::array<Vector3d, kJointCount>& joints,
                          const MergedMesh& merged) {
  const int tip = finger_root_joint(finger) + 3;
  const int nv = static_cast<int>(merged.verts.size());
  const Vector3d last = joints[tip - 1], before = joints[tip - 2];
  const int bone = joint_bone(tip - 1);
  Vector3d centroid = Vector3d::Zero();
  int count = 0;
  for (int v = 0; v < nv; ++v)
    if (merged.dominant_bone(v) == bone) centroid += merged.verts[v], ++count;
  Vector3d dir = count ? Vector3d((centroid / count - last).normalized()) : Vector3d::Zero();
  double reach = 0.0;
  if (count && dir.allFinite()) {
    for (int v = 0; v < nv; ++v)
      if (merged.dominant_bone(v) == bone) reach = std::max(reach, (merged.verts[v] - last).dot(dir));
  }
  if (!(reach > 0.0)) {
    dir = (last - before).normalized();
    reach = (last - before).norm() * kDistalRatio[finger];
  }
  return last + reach * dir;
}

RigJoints rig_joints_of(const std::vector<RigNode>& rig, const BoneMapping& mapping,
                        const MergedMesh& merged) {
  RigJoints out;
  for (int j = 0; j < kJointCount; ++j)
    if (mapping.node[j] >= 0) out.position[j] = rig[mapping.node[j]].position;
  for (int f = 0; f < kFingerCount; ++f) {
    const int tip = finger_root_joint(f) + 3;
    if (mapping.node[tip] >= 0) continue;
    out.extrapolated[tip] = true;
    out.position[tip] = extrapolated_tip(f, out.position, merged);
  }
  return out;
}

// ---- units ---------------------------------------------------------------------------------------

struct FileUnits {
  double scale;        // metres per file unit
  std::string reason;  // RigLoadSummary::units_reason
};

FileUnits file_units(const std::array<Vector3d, kJointCount>& joints, double units_scale,
                     const std::string& path) {
  const double length_file = (joints[kMiddleTip] - joints[kWrist]).norm();
  if (!(length_file > 0.0))
    throw Error(path + ": the wrist and the middle fingertip coincide; cannot size the hand");
  if (units_scale != 0.0) return {units_scale, "option"};
  const std::pair<double, const char*> units[] = {
      {1.0, "metres"}, {0.01, "centimetres"}, {0.001, "millimetres"}};
  for (const auto& [s, name] : units)
    if (length_file * s >= kPlausibleLength[0] && length_file * s <= kPlausibleLength[1])
      return {s, name};
  return {kReferenceHandLength / length_file, "normalised"};
}

// ---- frame and side ------------------------------------------------------------------------------

// The rig's palm axes (scene frame, file units).
PalmAxes palm_axes_of(const std::array<Vector3d, kJointCount>& joints, const std::string& path) {
  const PalmAxes palm = palm_axes(joints);
  if (!palm.y.allFinite() || !palm.x_right.allFinite())
    throw Error(path + ": degenerate palm (wrist, index, middle and little MCP are collinear)");
  return palm;
}

struct SideChoice {
  Side side;
  std::string reason;  // RigLoadSummary::side_reason
};

// The side, from the first that tells: the option, the bone names, the mesh node names, the bind
// pose, the file name; else right.
SideChoice rig_side(const RigLoadOptions& options, const BoneMapping& mapping, const RigScene& rs,
                    const RigJoints& joints, const PalmAxes& palm, const std::string& path) {
  if (options.side) return {*options.side, "option"};
  if (mapping.side_from_names) return {*mapping.side_from_names, "bone names"};
  // handforge's own files name their mesh node "right_hand" / "left_hand" (gltf_writer.cpp).
  if (auto s = side_of_mesh_nodes(rs.nodes, rs.meshes)) return {*s, "mesh node name"};
  // Fingers and thumb of a bind pose curl towards the palm: -z of a right hand's frame.
  double curl = 0.0;
  for (int f = 0; f < kFingerCount; ++f) {
    const int root = finger_root_joint(f);
    curl += (joints.position[root + 3] - joints.position[root]).normalized().dot(palm.z_right()) /
            kFingerCount;
  }
  if (std::abs(curl) > kSideCurlThreshold) return {curl < 0 ? Side::kRight : Side::kLeft, "bind pose"};
  if (auto s = side_from_name(std::filesystem::path(path).stem().string())) return {*s, "file name"};
  return {Side::kRight, "default"};
}

// File units, scene frame -> model frame (m): the rig's palm frame goes where the reference hand's
// palm frame is in the model frame, so that a rig shaped like the reference hand lands exactly on
// it (its palm y axis is tilted from the model's -y by the middle MCP's offset).
struct ToModelFrame {
  double scale;
  Matrix3d to_palm;
  Vector3d origin;  // the wrist
  Vector3d operator()(const Vector3d& p) const { return scale * (to_palm * (p - origin)); }
};

ToModelFrame to_model_frame(const PalmAxes& palm, Side side, double scale, const Vector3d& wrist) {
  const Matrix3d reference = side == Side::kRight ? reference_palm_frame()
                                                  : Matrix3d(mirror_x() * reference_palm_frame() * mirror_x());
  return {scale, reference * palm.frame(side).transpose(), wrist};
}

// ---- mesh ----------------------------------------------------------------------------------------

// The kMaxInfluences largest canonical bone weights of each vertex, renormalised.
void keep_largest_influences(const MergedMesh& merged, HandMesh& mesh) {
  const int nv = static_cast<int>(merged.verts.size());
  mesh.bone_index.setZero(nv, kMaxInfluences);
  mesh.bone_weight.setZero(nv, kMaxInfluences);
  for (int v = 0; v < nv; ++v) {
    const auto& weights = merged.weights[v];
    std::array<int, kBoneCount> order;
    for (int b = 0; b < kBoneCount; ++b) order[b] = b;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return weights[a] > weights[b]; });
    float sum = 0.f;
    for (int k = 0; k < kMaxInfluences; ++k) sum += weights[order[k]];
    for (int k = 0; k < kMaxInfluences; ++k) {
      const float w = weights[order[k]] / sum;
      mesh.bone_index(v, k) = static_cast<uint8_t>(w > 0.f ? order[k] : 0);
      mesh.bone_weight(v, k) = w;
    }
  }
}

// Decoded colours, else the dominant canonical bone's part, palm-dominated vertices below the
// wrist being forearm (rig_loader.h "Parts").
void assign_vertex_parts(const MergedMesh& merged, double hand_length, HandMesh& mesh) {
  const int nv = mesh.vertex_count();
  mesh.vertex_part.resize(nv);
  for (int v = 0; v < nv; ++v) {
    if (merged.colours) {
      mesh.vertex_part[v] = static_cast<uint8_t>(merged.colour_part[v]);
      continue;
    }
    const int b = mesh.bone_index(v, 0);
    const bool forearm = b == 0 && mesh.vertices(v, 1) > kForearmBelow * hand_length;
    mesh.vertex_part[v] = static_cast<uint8_t>(forearm ? kPartForearm : bone_part(b));
  }
  assign_triangle_parts(mesh);
}

HandMesh hand_mesh_of(const MergedMesh& merged, const ToModelFrame& to_model, double hand_length) {
  HandMesh mesh;
  const int nv = static_cast<int>(merged.verts.size());
  mesh.vertices.resize(nv, 3);
  for (int v = 0; v < nv; ++v) mesh.vertices.row(v) = to_model(merged.verts[v]).cast<float>().transpose();
  mesh.triangles.resize(static_cast<Eigen::Index>(merged.tris.size()), 3);
  for (size_t t = 0; t < merged.tris.size(); ++t)
    for (int c = 0; c < 3; ++c) mesh.triangles(t, c) = merged.tris[t][c];
  keep_largest_influences(merged, mesh);
  assign_vertex_parts(merged, hand_length, mesh);
  return mesh;
}

// ---- summary -------------------------------------------------------------------------------------

// What load_hand_model decided along the way, for RigLoadSummary.
struct RigDecisions {
  const RigScene& scene;
  const BoneMapping& mapping;
  const NodeBones& node_bones;
  const RigJoints& joints;
  const FileUnits& units;
  const SideChoice& side;
  bool colours;
  double hand_length;  // m
};

RigLoadSummary summary_of(const std::string& path, const RigDecisions& d, const HandModel& model) {
  RigLoadSummary s;
  s.path = path;
  s.meshes = static_cast<int>(d.scene.meshes.size());
  s.vertices = model.mesh.vertex_count();
  s.triangles = model.mesh.triangle_count();
  const std::vector<SceneNode>& nodes = d.scene.nodes;
  for (const auto& n : nodes)
    if (n.skin_bone) s.rig_bones.push_back(n.name);
  s.convention = d.mapping.convention;
  for (int j = 0; j < kJointCount; ++j) {
    s.joint_node[j] = d.mapping.node[j] >= 0 ? nodes[d.mapping.node[j]].name : "";
    s.joint_source[j] = d.joints.extrapolated[j] ? std::string("extrapolated")
                                                 : std::string(mapping_source_name(d.mapping.source[j]));
  }
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].skin_bone && d.node_bones.joint[i] < 0) {
      s.unmapped_bones.push_back(nodes[i].name);
      s.unmapped_bone_target.push_back(d.node_bones.bone[i]);
    }
  s.side = d.side.side;
  s.side_reason = d.side.reason;
  s.units_scale = d.units.scale;
  s.units_reason = d.units.reason;
  s.parts_from_colours = d.colours;
  s.mirrored_skin = d.scene.mirror;
  s.hand_length = d.hand_length;
  for (int v = 0; v < s.vertices; ++v) s.bounds.extend(model.mesh.vertices.row(v).transpose().cast<double>());
  return s;
}

}  // namespace

void RigLoadOptions::validate() const {
  if (!(units_scale >= 0.0) || !std::isfinite(units_scale))
    throw Error("units_scale: " + std::to_string(units_scale) +
                ", expected metres per file unit > 0, or 0 for automatic");
}

std::map<std::string, std::string> read_bone_map(const std::string& path) {
  const std::string text = read_checked_file(path, "a bone map", kMaxDocumentFileBytes);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object())
    throw Error(path + ": expected a JSON object {canonical joint name: rig bone name}");
  std::map<std::string, std::string> out;
  for (const auto& [key, value] : j.items()) {
    if (joint_from_name(key) < 0) {
      std::vector<std::string> names;
      for (int k = 0; k < kJointCount; ++k) names.emplace_back(joint_name(k));
      throw Error(path + ": unknown canonical joint '" + key + "' (expected one of " +
                  joined(names) + ")");
    }
    if (!value.is_string())
      throw Error(path + ": '" + key + "' must be a rig bone name (string), got " + value.dump());
    out[key] = value.get<std::string>();
  }
  return out;
}

HandModel load_hand_model(const std::string& path, const RigLoadOptions& options,
                          RigLoadSummary* summary_out) {
  options.validate();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(path + ": model file not found");
  checked_file_size(path, "a rig", kMaxModelFileBytes);  // assimp would read a device or a FIFO whole
  check_gltf_structure(path);  // assimp follows a glTF's lengths and indices unchecked
  Assimp::Importer importer;  // owns the scene the steps below read
  const RigScene scene = rig_scene_of(read_scene(importer, path), path);
  const std::vector<RigNode> rig = rig_nodes_of(scene);
  const BoneMapping mapping = map_rig_bones(rig, options, path);
  const NodeBones node_bones = node_bones_of(scene.nodes, mapping);
  const MergedMesh merged = merge_meshes(scene, node_bones.bone);
  const RigJoints joints = rig_joints_of(rig, mapping, merged);
  const FileUnits units = file_units(joints.position, options.units_scale, path);
  const PalmAxes palm = palm_axes_of(joints.position, path);
  const SideChoice side = rig_side(options, mapping, scene, joints, palm, path);
  const ToModelFrame to_model = to_model_frame(palm, side.side, units.scale, joints.position[kWrist]);

  std::array<Vector3d, kJointCount> model_joints;
  for (int j = 0; j < kJointCount; ++j) model_joints[j] = to_model(joints.position[j]);
  const double hand_length = (model_joints[kMiddleTip] - model_joints[kWrist]).norm();
  HandModel model;
  model.mesh = hand_mesh_of(merged, to_model, hand_length);
  model.skeleton = rest_skeleton_from_joints(model_joints, side.side);
  model.source = path;
  model.bind();
  if (summary_out)
    *summary_out = summary_of(
        path, {scene, mapping, node_bones, joints, units, side, merged.colours, hand_length}, model);
  return model;
}

}  // namespace handforge::render
