#include "render/hand/skinning.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <map>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace handforge::render {

SkinMatrices skin_matrices(const HandModel& model, const PosedSkeleton& posed) {
  SkinMatrices m;
  for (int b = 0; b < kBoneCount; ++b)
    m[b] = (posed.bones[b] * model.inverse_bind[b]).matrix().topRows<3>().cast<float>();
  return m;
}

Skinner::Skinner(const HandMesh& mesh) : vertex_count_(mesh.vertices.rows()) {
  // Vertices by their used bones in influence order, in vertex order within a group; the key packs
  // the count and the bones, one byte each.
  struct Group {
    uint8_t count = 0, bones[kMaxInfluences] = {};
    std::vector<int32_t> vertices;
  };
  std::map<uint64_t, Group> groups;
  for (Eigen::Index i = 0; i < vertex_count_; ++i) {
    Group used;
    uint64_t key = 0;
    for (int k = 0; k < kMaxInfluences; ++k)
      if (mesh.bone_weight(i, k) != 0.0f) {
        used.bones[used.count++] = mesh.bone_index(i, k);
        key = (key << 8) | mesh.bone_index(i, k);
      }
    Group& g = groups.try_emplace(key | (static_cast<uint64_t>(used.count) << 40), used).first->second;
    g.vertices.push_back(static_cast<int32_t>(i));
  }
  for (const auto& [key, group] : groups)
    for (size_t first = 0; first < group.vertices.size(); first += 4) {
      const std::vector<int32_t>& vertices = group.vertices;
      Pack p{};
      p.influences = group.count;
      std::copy(group.bones, group.bones + group.count, p.bone);
      for (int lane = 0; lane < 4; ++lane) {
        p.vertex[lane] = -1;
        if (first + lane >= vertices.size()) continue;
        const int32_t i = vertices[first + lane];
        p.vertex[lane] = i;
        p.x[lane] = mesh.vertices(i, 0), p.y[lane] = mesh.vertices(i, 1), p.z[lane] = mesh.vertices(i, 2);
        int used = 0;
        for (int k = 0; k < kMaxInfluences; ++k)
          if (mesh.bone_weight(i, k) != 0.0f) p.weight[used++][lane] = mesh.bone_weight(i, k);
      }
      packs_.push_back(p);
    }
}

namespace {

// One pack: out = sum over its influences of w * (M v), as the scalar
// o += w * (m00 x + m01 y + m02 z + m03) in each lane.
void blend(const Skinner::Pack& p, const SkinMatrices& matrices, float* dst) {
  alignas(16) float o[3][4];
#if defined(__SSE2__)
  const __m128 x = _mm_loadu_ps(p.x), y = _mm_loadu_ps(p.y), z = _mm_loadu_ps(p.z);
  __m128 acc[3] = {_mm_setzero_ps(), _mm_setzero_ps(), _mm_setzero_ps()};
  for (int k = 0; k < p.influences; ++k) {
    const Eigen::Matrix<float, 3, 4>& m = matrices[p.bone[k]];
    const __m128 w = _mm_loadu_ps(p.weight[k]);
    for (int r = 0; r < 3; ++r) {
      __m128 t = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(m(r, 0)), x), _mm_mul_ps(_mm_set1_ps(m(r, 1)), y));
      t = _mm_add_ps(_mm_add_ps(t, _mm_mul_ps(_mm_set1_ps(m(r, 2)), z)), _mm_set1_ps(m(r, 3)));
      acc[r] = _mm_add_ps(acc[r], _mm_mul_ps(w, t));
    }
  }
  for (int r = 0; r < 3; ++r) _mm_store_ps(o[r], acc[r]);
#else
  for (int lane = 0; lane < 4; ++lane) {
    float a[3] = {0.0f, 0.0f, 0.0f};
    for (int k = 0; k < p.influences; ++k) {
      const Eigen::Matrix<float, 3, 4>& m = matrices[p.bone[k]];
      const float w = p.weight[k][lane];
      for (int r = 0; r < 3; ++r)
        a[r] += w * (m(r, 0) * p.x[lane] + m(r, 1) * p.y[lane] + m(r, 2) * p.z[lane] + m(r, 3));
    }
    for (int r = 0; r < 3; ++r) o[r][lane] = a[r];
  }
#endif
  for (int lane = 0; lane < 4; ++lane) {
    if (p.vertex[lane] < 0) continue;
    float* v = dst + 3 * static_cast<size_t>(p.vertex[lane]);
    v[0] = o[0][lane], v[1] = o[1][lane], v[2] = o[2][lane];
  }
}

}  // namespace

void Skinner::skin(const SkinMatrices& matrices, VerticesF& out) const {
  out.resize(vertex_count_, 3);
  float* dst = out.data();
  // Grain of 512 packs (2048 vertices): large enough that TBB's scheduling cost is small against
  // the blending, small enough to split a 12K-vertex hand over two cores.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, packs_.size(), 512), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t i = range.begin(); i != range.end(); ++i) blend(packs_[i], matrices, dst);
  });
}

void skin(const HandMesh& mesh, const SkinMatrices& matrices, VerticesF& out) {
  Skinner(mesh).skin(matrices, out);
}

VerticesF pose_mesh(const HandModel& model, const HandPose& pose,
                    const std::optional<HandShape>& shape) {
  const PosedSkeleton posed = forward_kinematics(model.skeleton_for(shape), pose);
  VerticesF out;
  skin(model.mesh, skin_matrices(model, posed), out);
  return out;
}

}  // namespace handforge::render
