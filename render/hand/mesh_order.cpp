#include "render/hand/mesh_order.h"

#include <algorithm>
#include <numeric>

namespace handforge::render {

namespace {

// The low 10 bits of x spread to every third bit (bit i -> bit 3i).
uint32_t spread_bits(uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x30000ffu;
  x = (x | (x << 8)) & 0x300f00fu;
  x = (x | (x << 4)) & 0x30c30c3u;
  x = (x | (x << 2)) & 0x9249249u;
  return x;
}

// Positions in [0, 1023]^3 over the mesh's bounding box, interleaved x, y, z.
class MortonCode {
 public:
  explicit MortonCode(const VerticesF& v) : lo_(v.colwise().minCoeff()) {
    const float extent = (v.colwise().maxCoeff() - lo_).maxCoeff();
    scale_ = extent > 0.0f ? 1023.0f / extent : 0.0f;
  }
  uint32_t operator()(const Eigen::RowVector3f& p) const {
    const Eigen::RowVector3f q = ((p - lo_) * scale_).cwiseMax(0.0f).cwiseMin(1023.0f);
    return spread_bits(static_cast<uint32_t>(q.x())) | spread_bits(static_cast<uint32_t>(q.y())) << 1 |
           spread_bits(static_cast<uint32_t>(q.z())) << 2;
  }

 private:
  Eigen::RowVector3f lo_;
  float scale_ = 0.0f;
};

// Indices 0..n-1 sorted by code, ties in index order.
std::vector<int> order_by(const std::vector<uint32_t>& code) {
  std::vector<int> order(code.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return code[a] < code[b]; });
  return order;
}

}  // namespace

HandMesh spatially_ordered(const HandMesh& mesh) {
  const int nv = mesh.vertex_count(), nf = mesh.triangle_count();
  if (nv == 0) return mesh;
  const MortonCode morton(mesh.vertices);
  std::vector<uint32_t> vertex_code(nv), triangle_code(nf);
  for (int i = 0; i < nv; ++i) vertex_code[i] = morton(mesh.vertices.row(i));
  for (int t = 0; t < nf; ++t)
    triangle_code[t] = morton((mesh.vertices.row(mesh.triangles(t, 0)) + mesh.vertices.row(mesh.triangles(t, 1)) +
                               mesh.vertices.row(mesh.triangles(t, 2))) / 3.0f);
  const std::vector<int> vertex_order = order_by(vertex_code), triangle_order = order_by(triangle_code);

  HandMesh out = mesh;
  std::vector<int32_t> new_index(nv);
  for (int i = 0; i < nv; ++i) {
    const int from = vertex_order[i];
    new_index[from] = i;
    out.vertices.row(i) = mesh.vertices.row(from);
    out.bone_index.row(i) = mesh.bone_index.row(from);
    out.bone_weight.row(i) = mesh.bone_weight.row(from);
    if (static_cast<int>(mesh.vertex_part.size()) == nv) out.vertex_part[i] = mesh.vertex_part[from];
  }
  for (int t = 0; t < nf; ++t) {
    const int from = triangle_order[t];
    for (int k = 0; k < 3; ++k) out.triangles(t, k) = new_index[mesh.triangles(from, k)];
    if (static_cast<int>(mesh.triangle_part.size()) == nf) out.triangle_part[t] = mesh.triangle_part[from];
  }
  return out;
}

}  // namespace handforge::render
