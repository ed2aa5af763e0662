#include "render/hand/skinning.h"

#include <tbb/parallel_for.h>

namespace handforge::render {

SkinMatrices skin_matrices(const HandModel& model, const PosedSkeleton& posed) {
  SkinMatrices m;
  for (int b = 0; b < kBoneCount; ++b)
    m[b] = (posed.bones[b] * model.inverse_bind[b]).matrix().topRows<3>().cast<float>();
  return m;
}

void skin(const HandMesh& mesh, const SkinMatrices& matrices, VerticesF& out) {
  const Eigen::Index n = mesh.vertices.rows();
  out.resize(n, 3);
  const float* in = mesh.vertices.data();
  float* dst = out.data();
  // Grain of 2048 vertices: large enough that TBB's scheduling cost is small against the few ns
  // per vertex of blending, small enough to split a 12K-vertex hand over two cores.
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 2048),
                    [&](const tbb::blocked_range<Eigen::Index>& range) {
    for (Eigen::Index i = range.begin(); i != range.end(); ++i) {
      const float x = in[3 * i], y = in[3 * i + 1], z = in[3 * i + 2];
      float ox = 0.0f, oy = 0.0f, oz = 0.0f;
      // Transform by each influence and blend the results: the same sum as blending the
      // matrices, but it skips the unused influences (most vertices have one or two).
      for (int k = 0; k < kMaxInfluences; ++k) {
        const float w = mesh.bone_weight(i, k);
        if (w == 0.0f) continue;
        const Eigen::Matrix<float, 3, 4>& m = matrices[mesh.bone_index(i, k)];
        ox += w * (m(0, 0) * x + m(0, 1) * y + m(0, 2) * z + m(0, 3));
        oy += w * (m(1, 0) * x + m(1, 1) * y + m(1, 2) * z + m(1, 3));
        oz += w * (m(2, 0) * x + m(2, 1) * y + m(2, 2) * z + m(2, 3));
      }
      dst[3 * i] = ox, dst[3 * i + 1] = oy, dst[3 * i + 2] = oz;
    }
  });
}

VerticesF pose_mesh(const HandModel& model, const HandPose& pose,
                    const std::optional<HandShape>& shape) {
  const PosedSkeleton posed = forward_kinematics(model.skeleton_for(shape), pose);
  VerticesF out;
  skin(model.mesh, skin_matrices(model, posed), out);
  return out;
}

}  // namespace handforge::render
