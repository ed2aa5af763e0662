#include "render/raycast/primitive_meshes.h"

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include "core/error.h"
#include "render/hand/kinematics.h"

namespace handforge::render {

void make_icosphere(const Eigen::Vector3f& centre, float radius, int subdivisions,
                    VerticesF& vertices, TrianglesI& triangles) {
  if (subdivisions < 0 || subdivisions > 8)
    throw Error("icosphere subdivisions: " + std::to_string(subdivisions) + ", expected 0..8");
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, phi, 0}, {1, phi, 0},  {-1, -phi, 0}, {1, -phi, 0},
                                    {0, -1, phi}, {0, 1, phi},  {0, -1, -phi}, {0, 1, -phi},
                                    {phi, 0, -1}, {phi, 0, 1},  {-phi, 0, -1}, {-phi, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {
      {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      midpoint.emplace(key, static_cast<int>(v.size()) - 1);
      return static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(4 * f.size());
    for (const auto& t : f) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    f.swap(next);
  }
  vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i)
    vertices.row(static_cast<Eigen::Index>(i)) = (centre.cast<double>() + radius * v[i]).cast<float>().transpose();
  triangles.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i)
    triangles.row(static_cast<Eigen::Index>(i)) << f[i][0], f[i][1], f[i][2];
}

int append_capsule(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius, int segments,
                   int cap_rings, int bands, VerticesF& vertices, TrianglesI& triangles) {
  if (segments < 3 || cap_rings < 1 || bands < 1 || !(radius > 0.0f) || (b - a).norm() <= 0.0f)
    throw Error("capsule: segments >= 3, cap_rings >= 1, bands >= 1, radius > 0 and a != b expected");
  const Eigen::Vector3d pa = a.cast<double>(), pb = b.cast<double>();
  const Eigen::Vector3d d = (pb - pa).normalized();
  // Orthonormal e1, e2 with e1 x e2 = d, so that increasing angle runs counter-clockwise about d.
  const Eigen::Vector3d helper = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = helper.cross(d).normalized();
  const Eigen::Vector3d e2 = d.cross(e1);
  const double r = radius;
  // Rows of rings from the pole at a to the pole at b: (centre on the axis, ring radius).
  std::vector<std::pair<Eigen::Vector3d, double>> rows;
  for (int i = 1; i <= cap_rings; ++i) {
    const double t = 0.5 * std::numbers::pi * i / cap_rings;  // from the pole to the equator
    rows.push_back({pa - d * (r * std::cos(t)), r * std::sin(t)});
  }
  for (int i = 1; i < bands; ++i) rows.push_back({pa + (pb - pa) * (double(i) / bands), r});
  for (int i = cap_rings; i >= 1; --i) {
    const double t = 0.5 * std::numbers::pi * i / cap_rings;
    rows.push_back({pb + d * (r * std::cos(t)), r * std::sin(t)});
  }
  const int rings = static_cast<int>(rows.size());
  const int first = static_cast<int>(vertices.rows());
  const int added = rings * segments + 2;
  vertices.conservativeResize(first + added, 3);
  const int pole_a = first, pole_b = first + 1 + rings * segments;
  vertices.row(pole_a) = (pa - d * r).cast<float>().transpose();
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double th = 2.0 * std::numbers::pi * j / segments;
      const Eigen::Vector3d p = rows[i].first + rows[i].second * (std::cos(th) * e1 + std::sin(th) * e2);
      vertices.row(first + 1 + i * segments + j) = p.cast<float>().transpose();
    }
  vertices.row(pole_b) = (pb + d * r).cast<float>().transpose();

  auto at = [&](int i, int j) { return first + 1 + i * segments + (j % segments); };
  std::vector<std::array<int, 3>> f;
  // Row i -> i + 1 runs along +d and j runs counter-clockwise about d: (i, j), (i, j+1), (i+1, j)
  // has normal (tangent x d) = outward.
  for (int j = 0; j < segments; ++j) f.push_back({pole_a, at(0, j + 1), at(0, j)});
  for (int i = 0; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      f.push_back({at(i, j), at(i, j + 1), at(i + 1, j)});
      f.push_back({at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)});
    }
  for (int j = 0; j < segments; ++j) f.push_back({at(rings - 1, j), at(rings - 1, j + 1), pole_b});
  const int t0 = static_cast<int>(triangles.rows());
  triangles.conservativeResize(t0 + static_cast<Eigen::Index>(f.size()), 3);
  for (size_t k = 0; k < f.size(); ++k) triangles.row(t0 + static_cast<Eigen::Index>(k)) << f[k][0], f[k][1], f[k][2];
  return first;
}

namespace {

// Appends the triangles `f` (indices relative to `first`), each turned to face away from `centre`:
// the outside of a convex solid is where its centre is not.
void append_convex_faces(const std::vector<std::array<int, 3>>& f, int first, const Eigen::Vector3f& centre,
                         VerticesF& vertices, TrianglesI& triangles) {
  const int t0 = static_cast<int>(triangles.rows());
  triangles.conservativeResize(t0 + static_cast<Eigen::Index>(f.size()), 3);
  for (size_t k = 0; k < f.size(); ++k) {
    const int a = first + f[k][0], b = first + f[k][1], c = first + f[k][2];
    const Eigen::Vector3f pa = vertices.row(a).transpose(), pb = vertices.row(b).transpose(),
                          pc = vertices.row(c).transpose();
    const bool outward = (pb - pa).cross(pc - pa).dot((pa + pb + pc) / 3.0f - centre) >= 0.0f;
    triangles.row(t0 + static_cast<Eigen::Index>(k)) << a, outward ? b : c, outward ? c : b;
  }
}

}  // namespace

int append_box(const Eigen::Vector3f& centre, const Eigen::Matrix3f& rotation, const Eigen::Vector3f& half_edges,
               VerticesF& vertices, TrianglesI& triangles) {
  if (!(half_edges.minCoeff() > 0.0f)) throw Error("box: half edges > 0 expected");
  const int first = static_cast<int>(vertices.rows());
  vertices.conservativeResize(first + 8, 3);
  // Corner k has the sign of bit 0 along x, bit 1 along y, bit 2 along z.
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3f local((k & 1) ? half_edges.x() : -half_edges.x(), (k & 2) ? half_edges.y() : -half_edges.y(),
                                (k & 4) ? half_edges.z() : -half_edges.z());
    vertices.row(first + k) = (centre + rotation * local).transpose();
  }
  std::vector<std::array<int, 3>> f;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      // The face's four corners in cyclic order: the other two axes' bits as (0,0) (1,0) (1,1) (0,1).
      const int a = 1 << ((axis + 1) % 3), b = 1 << ((axis + 2) % 3), s = side << axis;
      f.push_back({s, s | a, s | a | b});
      f.push_back({s, s | a | b, s | b});
    }
  append_convex_faces(f, first, centre, vertices, triangles);
  return first;
}

int append_cylinder(const Eigen::Vector3f& centre, const Eigen::Matrix3f& rotation, float radius, float half_height,
                    int segments, VerticesF& vertices, TrianglesI& triangles) {
  if (segments < 3 || !(radius > 0.0f) || !(half_height > 0.0f))
    throw Error("cylinder: segments >= 3, radius > 0 and half height > 0 expected");
  const int first = static_cast<int>(vertices.rows());
  // Vertex 0 and 1: the cap centres; then segments vertices of the bottom ring, then the top ring.
  vertices.conservativeResize(first + 2 + 2 * segments, 3);
  const Eigen::Vector3f axis = rotation.col(2) * half_height;
  vertices.row(first) = (centre - axis).transpose();
  vertices.row(first + 1) = (centre + axis).transpose();
  for (int j = 0; j < segments; ++j) {
    const double th = 2.0 * std::numbers::pi * j / segments;
    const Eigen::Vector3f out = rotation * Eigen::Vector3f(static_cast<float>(radius * std::cos(th)),
                                                           static_cast<float>(radius * std::sin(th)), 0.0f);
    vertices.row(first + 2 + j) = (centre + out - axis).transpose();
    vertices.row(first + 2 + segments + j) = (centre + out + axis).transpose();
  }
  std::vector<std::array<int, 3>> f;
  for (int j = 0; j < segments; ++j) {
    const int b0 = 2 + j, b1 = 2 + (j + 1) % segments, t0 = b0 + segments, t1 = b1 + segments;
    f.push_back({0, b1, b0});
    f.push_back({1, t0, t1});
    f.push_back({b0, b1, t1});
    f.push_back({b0, t1, t0});
  }
  append_convex_faces(f, first, centre, vertices, triangles);
  return first;
}

HandModel make_capsule_hand_model(const HandShape& shape, int segments) {
  if (segments < 3) throw Error("capsule hand segments: " + std::to_string(segments) + ", expected >= 3");
  HandModel model;
  model.skeleton = make_rest_skeleton(shape);
  model.shape = shape;
  model.source = "capsule hand";
  const PosedSkeleton rest = forward_kinematics(model.skeleton, HandPose{});
  // Tessellation per capsule: segments around, segments / 3 rings per cap, segments / 2 bands:
  // 2 * segments * (2 * cap_rings + bands - 1) triangles (1 296 at 24 segments).
  const int cap_rings = std::max(1, segments / 3), bands = std::max(1, segments / 2);
  HandMesh& mesh = model.mesh;
  mesh.vertices.resize(0, 3);
  mesh.triangles.resize(0, 3);
  std::vector<int> vertex_bone;
  for (int b = 0; b < kBoneCount; ++b) {
    const int j = bone_joint(b);
    Eigen::Vector3f a = rest.joints[j].cast<float>(), c;
    float radius;
    if (b == 0) {
      // The palm: wrist to middle MCP, as thick as a palm (~25 mm), so that the MCP joints lie
      // under as much flesh as on a real hand.
      c = rest.joints[kMiddleMcp].cast<float>();
      radius = static_cast<float>(0.15 * shape.hand_width);
      a += (c - a).normalized() * radius * 0.5f;
    } else {
      c = rest.joints[j + 1].cast<float>();
      radius = static_cast<float>(0.5 * (model.skeleton.radius[j] + model.skeleton.radius[j + 1]));
    }
    append_capsule(a, c, radius, segments, cap_rings, bands, mesh.vertices, mesh.triangles);
    vertex_bone.resize(mesh.vertices.rows(), b);
  }
  const Eigen::Index n = mesh.vertices.rows();
  mesh.bone_index = BoneIndices::Zero(n, kMaxInfluences);
  mesh.bone_weight = BoneWeights::Zero(n, kMaxInfluences);
  mesh.vertex_part.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    mesh.bone_index(i, 0) = static_cast<uint8_t>(vertex_bone[i]);
    mesh.bone_weight(i, 0) = 1.0f;
    mesh.vertex_part[i] = static_cast<uint8_t>(bone_part(vertex_bone[i]));
  }
  assign_triangle_parts(mesh);
  model.bind();
  return model;
}

}  // namespace handforge::render
