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

#include "core/error.h"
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
    if (int& count = seen[name]; count++ > 0) name += "#" + std::to_string(count);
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

// Palm frame (columns x, y, z) of the reference right hand in the model frame, built as the rig's:
// y from the middle MCP to the wrist, x across the knuckles (little -> index), z = x cross y.
Matrix3d palm_frame(const std::array<Vector3d, kJointCount>& j) {
  const Vector3d y = (j[kWrist] - j[kMiddleMcp]).normalized();
  Vector3d x = j[kIndexMcp] - j[kLittleMcp];
  x = (x - x.dot(y) * y).normalized();
  Matrix3d f;
  f << x, y, x.cross(y);
  return f;
}

const Matrix3d& reference_palm_frame() {
  static const Matrix3d f =
      palm_frame(forward_kinematics(make_rest_skeleton(HandShape{}), HandPose{}).joints);
  return f;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

void RigLoadOptions::validate() const {
  if (!(units_scale >= 0.0) || !std::isfinite(units_scale))
    throw Error("units_scale: " + std::to_string(units_scale) +
                ", expected metres per file unit > 0, or 0 for automatic");
}

std::map<std::string, std::string> read_bone_map(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": bone map file not found or not readable");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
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
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": model file not found");

  // ---- read ----
  Assimp::Importer importer;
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

  std::vector<SceneNode> nodes = flatten(scene);
  std::unordered_map<std::string, int> by_name;  // assimp name -> first node of that name
  for (int i = 0; i < (int)nodes.size(); ++i) by_name.emplace(nodes[i].node->mName.C_Str(), i);
  const std::vector<MeshInstance> meshes = mesh_instances(scene, nodes);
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
  compute_bind(nodes, meshes, by_name, path);
  // A file may display its mesh mirrored: skinning matrices G_bone * offset with a negative
  // determinant (relative to the mesh node), e.g. a mirroring armature or Collada bind-shape
  // matrix (the NYU ModelFit LibHand files differ only by such a mirror). The model is the hand
  // as displayed, so then the mesh-space geometry is mirrored (x -> -x) and the winding flipped.
  bool mirror = false;
  {
    int negative = 0, total = 0;
    for (const auto& mi : meshes)
      for (unsigned b = 0; b < mi.mesh->mNumBones; ++b) {
        const aiBone* bone = mi.mesh->mBones[b];
        const Matrix4d skin = nodes[by_name.at(bone->mName.C_Str())].global *
                              to_eigen(bone->mOffsetMatrix);
        negative += skin.topLeftCorner<3, 3>().determinant() *
                        nodes[mi.node].global.topLeftCorner<3, 3>().determinant() < 0.0;
        ++total;
      }
    mirror = 2 * negative > total;
  }
  const Vector3d reflect = mirror ? Vector3d(-1, 1, 1) : Vector3d(1, 1, 1);

  // ---- map bones ----
  std::vector<RigNode> rig(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) {
    rig[i].name = nodes[i].name;
    rig[i].parent = nodes[i].parent < 0 ? "" : nodes[nodes[i].parent].name;
    rig[i].position = reflect.cwiseProduct(nodes[i].bind->block<3, 1>(0, 3));
    rig[i].skin_bone = nodes[i].skin_bone;
  }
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
  {
    std::vector<std::string> missing;
    for (int j : mapping.unmapped_joints())
      if (joint_index_in_finger(j) != 3) missing.emplace_back(joint_name(j));
    if (!missing.empty())
      throw Error(path + ": joints left unmapped: " + joined(missing) +
                  " (name them in a bone map: canonical joint name -> rig bone name)");
  }

  // Canonical bone of each node: that of its own or its nearest mapped ancestor's joint (a node at
  // a tip drives the finger's last bone); nodes above the wrist drive the palm.
  std::vector<int> node_joint(nodes.size(), -1);
  for (int j = 0; j < kJointCount; ++j)
    if (mapping.node[j] >= 0) node_joint[mapping.node[j]] = j;
  std::vector<int> node_bone(nodes.size(), 0);
  for (size_t i = 0; i < nodes.size(); ++i) {  // parents come first
    const int j = node_joint[i];
    if (j >= 0) node_bone[i] = joint_index_in_finger(j) == 3 ? joint_bone(j - 1) : joint_bone(j);
    else node_bone[i] = nodes[i].parent >= 0 ? node_bone[nodes[i].parent] : 0;
  }

  // ---- merge meshes (file units, bind pose, scene frame) ----
  std::vector<Vector3d> verts;
  std::vector<std::array<int, 3>> tris;
  std::vector<std::array<float, kBoneCount>> weights;
  std::vector<int> colour_part;
  bool colours = true;
  for (const auto& mi : meshes) {
    const aiMesh* mesh = mi.mesh;
    const int base = static_cast<int>(verts.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v)
      verts.push_back(reflect.cwiseProduct(apply(nodes[mi.node].global, mesh->mVertices[v])));
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      const int b = mirror ? 2 : 1, c = mirror ? 1 : 2;
      tris.push_back({base + (int)face.mIndices[0], base + (int)face.mIndices[b],
                      base + (int)face.mIndices[c]});
    }
    weights.resize(verts.size(), std::array<float, kBoneCount>{});
    for (unsigned b = 0; b < mesh->mNumBones; ++b) {
      const aiBone* bone = mesh->mBones[b];
      const int cb = node_bone[by_name.at(bone->mName.C_Str())];
      for (unsigned k = 0; k < bone->mNumWeights; ++k)
        weights[base + bone->mWeights[k].mVertexId][cb] += bone->mWeights[k].mWeight;
    }
    // Unweighted vertices (or an unskinned mesh) follow the node the mesh hangs from.
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      auto& w = weights[base + v];
      float sum = 0.f;
      for (float x : w) sum += x;
      if (!(sum > 0.f)) w[node_bone[mi.node]] = 1.f;
    }
    colours = colours && mesh->HasVertexColors(0);
    for (unsigned v = 0; v < mesh->mNumVertices && colours; ++v) {
      const aiColor4D& c = mesh->mColors[0][v];
      auto q = [](float x) { return static_cast<uint8_t>(std::clamp(std::lround(x * 255.f), 0L, 255L)); };
      const int part = part_from_colour(Rgb8{q(c.r), q(c.g), q(c.b)});
      if (part < 1) colours = false;
      colour_part.push_back(part);
    }
  }
  const int nv = static_cast<int>(verts.size());
  auto dominant = [&](int v) {
    return static_cast<int>(std::max_element(weights[v].begin(), weights[v].end()) -
                            weights[v].begin());
  };

  // ---- joints (file units) and extrapolated tips ----
  std::array<Vector3d, kJointCount> joints;
  for (int j = 0; j < kJointCount; ++j)
    if (mapping.node[j] >= 0) joints[j] = rig[mapping.node[j]].position;
  std::array<bool, kJointCount> extrapolated{};
  for (int f = 0; f < kFingerCount; ++f) {
    const int tip = finger_root_joint(f) + 3;
    if (mapping.node[tip] >= 0) continue;
    extrapolated[tip] = true;
    const Vector3d last = joints[tip - 1], before = joints[tip - 2];
    const int bone = joint_bone(tip - 1);
    Vector3d centroid = Vector3d::Zero();
    int count = 0;
    for (int v = 0; v < nv; ++v)
      if (dominant(v) == bone) centroid += verts[v], ++count;
    Vector3d dir = count ? Vector3d((centroid / count - last).normalized()) : Vector3d::Zero();
    double reach = 0.0;
    if (count && dir.allFinite()) {
      for (int v = 0; v < nv; ++v)
        if (dominant(v) == bone) reach = std::max(reach, (verts[v] - last).dot(dir));
    }
    if (!(reach > 0.0)) {
      dir = (last - before).normalized();
      reach = (last - before).norm() * kDistalRatio[f];
    }
    joints[tip] = last + reach * dir;
  }

  // ---- units ----
  const double length_file = (joints[kMiddleTip] - joints[kWrist]).norm();
  if (!(length_file > 0.0))
    throw Error(path + ": the wrist and the middle fingertip coincide; cannot size the hand");
  double scale = options.units_scale;
  std::string units_reason = "option";
  if (scale == 0.0) {
    const std::pair<double, const char*> units[] = {
        {1.0, "metres"}, {0.01, "centimetres"}, {0.001, "millimetres"}};
    for (const auto& [s, name] : units)
      if (scale == 0.0 && length_file * s >= kPlausibleLength[0] &&
          length_file * s <= kPlausibleLength[1]) {
        scale = s;
        units_reason = name;
      }
    if (scale == 0.0) {
      scale = kReferenceHandLength / length_file;
      units_reason = "normalised";
    }
  }

  // ---- frame and side ----
  const Vector3d y = (joints[kWrist] - joints[kMiddleMcp]).normalized();
  Vector3d x_right = joints[kIndexMcp] - joints[kLittleMcp];
  x_right = (x_right - x_right.dot(y) * y).normalized();
  if (!y.allFinite() || !x_right.allFinite())
    throw Error(path + ": degenerate palm (wrist, index, middle and little MCP are collinear)");
  const Vector3d z_right = x_right.cross(y);  // back of a right hand
  Side side = Side::kRight;
  std::string side_reason = "default";
  if (options.side) {
    side = *options.side;
    side_reason = "option";
  } else if (mapping.side_from_names) {
    side = *mapping.side_from_names;
    side_reason = "bone names";
  } else if (auto s = side_of_mesh_nodes(nodes, meshes)) {
    // handforge's own files name their mesh node "right_hand" / "left_hand" (gltf_writer.cpp).
    side = *s;
    side_reason = "mesh node name";
  } else {
    // Fingers and thumb of a bind pose curl towards the palm: -z of a right hand's frame.
    double curl = 0.0;
    for (int f = 0; f < kFingerCount; ++f) {
      const int root = finger_root_joint(f);
      curl += (joints[root + 3] - joints[root]).normalized().dot(z_right) / kFingerCount;
    }
    if (std::abs(curl) > kSideCurlThreshold) {
      side = curl < 0 ? Side::kRight : Side::kLeft;
      side_reason = "bind pose";
    } else if (auto s = side_from_name(std::filesystem::path(path).stem().string())) {
      side = *s;
      side_reason = "file name";
    }
  }
  Matrix3d frame;  // columns: the rig's palm axes in the scene frame
  const Vector3d x = side == Side::kRight ? x_right : Vector3d(-x_right);
  frame << x, y, x.cross(y);
  // The rig's palm frame goes where the reference hand's palm frame is in the model frame, so
  // that a rig shaped like the reference hand lands exactly on it (its palm y axis is tilted
  // from the model's -y by the middle MCP's offset).
  const Matrix3d reference = side == Side::kRight ? reference_palm_frame()
                                                  : Matrix3d(mirror_x() * reference_palm_frame() * mirror_x());
  const Matrix3d to_palm = reference * frame.transpose();
  const Vector3d origin = joints[kWrist];
  auto to_model = [&](const Vector3d& p) -> Vector3d { return scale * (to_palm * (p - origin)); };

  // ---- mesh ----
  HandModel model;
  HandMesh& mesh = model.mesh;
  mesh.vertices.resize(nv, 3);
  for (int v = 0; v < nv; ++v) mesh.vertices.row(v) = to_model(verts[v]).cast<float>().transpose();
  mesh.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t)
    for (int c = 0; c < 3; ++c) mesh.triangles(t, c) = tris[t][c];
  mesh.bone_index.setZero(nv, kMaxInfluences);
  mesh.bone_weight.setZero(nv, kMaxInfluences);
  for (int v = 0; v < nv; ++v) {
    std::array<int, kBoneCount> order;
    for (int b = 0; b < kBoneCount; ++b) order[b] = b;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return weights[v][a] > weights[v][b]; });
    float sum = 0.f;
    for (int k = 0; k < kMaxInfluences; ++k) sum += weights[v][order[k]];
    for (int k = 0; k < kMaxInfluences; ++k) {
      const float w = weights[v][order[k]] / sum;
      mesh.bone_index(v, k) = static_cast<uint8_t>(w > 0.f ? order[k] : 0);
      mesh.bone_weight(v, k) = w;
    }
  }
  std::array<Vector3d, kJointCount> model_joints;
  for (int j = 0; j < kJointCount; ++j) model_joints[j] = to_model(joints[j]);
  const double hand_length = (model_joints[kMiddleTip] - model_joints[kWrist]).norm();
  mesh.vertex_part.resize(nv);
  for (int v = 0; v < nv; ++v) {
    if (colours) {
      mesh.vertex_part[v] = static_cast<uint8_t>(colour_part[v]);
      continue;
    }
    const int b = mesh.bone_index(v, 0);
    const bool forearm = b == 0 && mesh.vertices(v, 1) > kForearmBelow * hand_length;
    mesh.vertex_part[v] = static_cast<uint8_t>(forearm ? kPartForearm : bone_part(b));
  }
  assign_triangle_parts(mesh);

  model.skeleton = rest_skeleton_from_joints(model_joints, side);
  model.source = path;
  model.bind();

  if (summary_out) {
    RigLoadSummary& s = *summary_out;
    s = RigLoadSummary{};
    s.path = path;
    s.meshes = static_cast<int>(meshes.size());
    s.vertices = nv;
    s.triangles = mesh.triangle_count();
    for (const auto& n : nodes)
      if (n.skin_bone) s.rig_bones.push_back(n.name);
    s.convention = mapping.convention;
    for (int j = 0; j < kJointCount; ++j) {
      s.joint_node[j] = mapping.node[j] >= 0 ? rig[mapping.node[j]].name : "";
      s.joint_source[j] = extrapolated[j] ? std::string("extrapolated")
                                          : std::string(mapping_source_name(mapping.source[j]));
    }
    for (size_t i = 0; i < nodes.size(); ++i)
      if (nodes[i].skin_bone && node_joint[i] < 0) {
        s.unmapped_bones.push_back(nodes[i].name);
        s.unmapped_bone_target.push_back(node_bone[i]);
      }
    s.side = side;
    s.side_reason = side_reason;
    s.units_scale = scale;
    s.units_reason = units_reason;
    s.parts_from_colours = colours;
    s.mirrored_skin = mirror;
    s.hand_length = hand_length;
    for (int v = 0; v < nv; ++v) s.bounds.extend(mesh.vertices.row(v).transpose().cast<double>());
  }
  return model;
}

}  // namespace handforge::render
