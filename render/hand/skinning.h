#pragma once
// Linear blend skinning (docs/design.md §4), parallel over vertices with TBB.
#include "render/hand/hand_mesh.h"

namespace handforge::render {

// Skinning matrices M_b = bones_b * inverse_bind_b as 3x4 floats, one per canonical bone.
using SkinMatrices = std::array<Eigen::Matrix<float, 3, 4>, kBoneCount>;
SkinMatrices skin_matrices(const HandModel& model, const PosedSkeleton& posed);

// v'_i = sum_k w_ik M_{b_ik} v_i. `out` is resized to #V x 3 (m, camera frame).
void skin(const HandMesh& mesh, const SkinMatrices& matrices, VerticesF& out);

// Convenience: FK of `pose` (with `shape` for parametric models) and skinning in one call.
VerticesF pose_mesh(const HandModel& model, const HandPose& pose,
                    const std::optional<HandShape>& shape = std::nullopt);

}  // namespace handforge::render
