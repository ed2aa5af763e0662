#pragma once
// Linear blend skinning (docs/design.md §4), parallel over vertices with TBB.
#include <vector>

#include "render/hand/hand_mesh.h"

namespace handforge::render {

// Skinning matrices M_b = bones_b * inverse_bind_b as 3x4 floats, one per canonical bone.
using SkinMatrices = std::array<Eigen::Matrix<float, 3, 4>, kBoneCount>;
SkinMatrices skin_matrices(const HandModel& model, const PosedSkeleton& posed);

// v'_i = sum_k w_ik M_{b_ik} v_i over the used influences k (weight != 0) in index order, in float.
// Prepared once per mesh: the vertices grouped by their bones, four at a time, so that a group's
// four vertices blend the same matrices side by side in SIMD lanes with no branch on the
// influence count. Each vertex gets the same sums in the same order as one at a time.
class Skinner {
 public:
  explicit Skinner(const HandMesh& mesh);
  // `out` is resized to #V x 3 (m, camera frame).
  void skin(const SkinMatrices& matrices, VerticesF& out) const;

  // Four vertices with the same used bones (unused lanes: vertex -1).
  struct Pack {
    int32_t vertex[4];
    float x[4], y[4], z[4];  // bind pose
    float weight[kMaxInfluences][4];
    uint8_t bone[kMaxInfluences];
    uint8_t influences;
  };

 private:
  Eigen::Index vertex_count_ = 0;
  std::vector<Pack> packs_;
};

// Skinner(mesh).skin(matrices, out), for one-off poses (a renderer keeps its Skinner).
void skin(const HandMesh& mesh, const SkinMatrices& matrices, VerticesF& out);

// Convenience: FK of `pose` (with `shape` for parametric models) and skinning in one call.
VerticesF pose_mesh(const HandModel& model, const HandPose& pose,
                    const std::optional<HandShape>& shape = std::nullopt);

}  // namespace handforge::render
