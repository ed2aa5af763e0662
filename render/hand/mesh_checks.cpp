#include "render/hand/mesh_checks.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

namespace handforge::render {
namespace {

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

MeshTopologyReport check_topology(const HandMesh& mesh) {
  MeshTopologyReport r;
  const int nv = mesh.vertex_count();
  const int nf = mesh.triangle_count();
  r.vertices = nv;
  r.triangles = nf;
  r.min_triangle_area = nf > 0 ? std::numeric_limits<double>::infinity() : 0.0;

  // Directed edges as 64-bit keys (from << 32 | to), sorted: counts of each undirected edge and of
  // each direction follow from runs in the sorted list, deterministically and without hashing.
  std::vector<uint64_t> directed;
  directed.reserve(static_cast<size_t>(nf) * 3);
  std::vector<char> referenced(nv, 0);
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  for (int t = 0; t < nf; ++t) {
    const int a = mesh.triangles(t, 0), b = mesh.triangles(t, 1), c = mesh.triangles(t, 2);
    if (a < 0 || b < 0 || c < 0 || a >= nv || b >= nv || c >= nv) {
      ++r.invalid_indices;
      continue;
    }
    referenced[a] = referenced[b] = referenced[c] = 1;
    parent[find_root(parent, a)] = find_root(parent, b);
    parent[find_root(parent, b)] = find_root(parent, c);
    const Eigen::Vector3d pa = mesh.vertices.row(a).cast<double>().transpose();
    const Eigen::Vector3d pb = mesh.vertices.row(b).cast<double>().transpose();
    const Eigen::Vector3d pc = mesh.vertices.row(c).cast<double>().transpose();
    const double area = 0.5 * (pb - pa).cross(pc - pa).norm();
    r.min_triangle_area = std::min(r.min_triangle_area, area);
    if (area <= kDegenerateArea || a == b || b == c || a == c) ++r.degenerate_triangles;
    r.max_edge_length = std::max({r.max_edge_length, (pb - pa).norm(), (pc - pb).norm(),
                                  (pa - pc).norm()});
    r.signed_volume += pa.dot(pb.cross(pc)) / 6.0;  // divergence theorem over the closed surface
    const int v[3] = {a, b, c};
    for (int k = 0; k < 3; ++k)
      directed.push_back(static_cast<uint64_t>(v[k]) << 32 | static_cast<uint32_t>(v[(k + 1) % 3]));
  }

  std::vector<uint64_t> undirected(directed.size());
  for (size_t i = 0; i < directed.size(); ++i) {
    const uint64_t from = directed[i] >> 32, to = directed[i] & 0xffffffffu;
    undirected[i] = std::min(from, to) << 32 | std::max(from, to);
  }
  std::sort(directed.begin(), directed.end());
  std::sort(undirected.begin(), undirected.end());
  r.consistent_orientation =
      std::adjacent_find(directed.begin(), directed.end()) == directed.end();
  int edges = 0;
  for (size_t i = 0; i < undirected.size();) {
    size_t j = i;
    while (j < undirected.size() && undirected[j] == undirected[i]) ++j;
    const size_t count = j - i;
    if (count == 1) ++r.boundary_edges;
    if (count > 2) ++r.nonmanifold_edges;
    ++edges;
    i = j;
  }

  int used = 0;
  for (int i = 0; i < nv; ++i) {
    if (!referenced[i]) {
      ++r.unreferenced_vertices;
      continue;
    }
    ++used;
    if (find_root(parent, i) == i) ++r.components;
  }
  r.euler_characteristic = used - edges + (nf - r.invalid_indices);
  r.outward_orientation = r.signed_volume > 0.0;
  r.watertight = nf > 0 && r.invalid_indices == 0 && r.boundary_edges == 0 &&
                 r.nonmanifold_edges == 0 && r.consistent_orientation;
  if (nf == 0) r.min_triangle_area = 0.0;
  return r;
}

}  // namespace handforge::render
