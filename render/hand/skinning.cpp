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
  // Grain of 2048 vertices: large enough that TBB's scheduling cost is small against the
  // ~4 ns per vertex of blending, small enough to split a 10K-vertex hand over two cores.
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 2048),
                    [&](const tbb::blocked_range<Eigen::Index>& range) {
    for (Eigen::Index i = range.begin(); i != range.end(); ++i) {
      Eigen::Matrix<float, 3, 4> blend = mesh.bone_weight(i, 0) * matrices[mesh.bone_index(i, 0)];
      for (int k = 1; k < kMaxInfluences; ++k) {
        const float w = mesh.bone_weight(i, k);
        if (w != 0.0f) blend += w * matrices[mesh.bone_index(i, k)];
      }
      const Eigen::Vector3f v = mesh.vertices.row(i).transpose();
      out.row(i) = (blend.leftCols<3>() * v + blend.col(3)).transpose();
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
