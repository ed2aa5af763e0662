#include "render/hand/hand_mesh.h"

#include <map>

#include "core/error.h"

namespace handforge::render {

void HandModel::bind() {
  const PosedSkeleton rest = forward_kinematics(skeleton, HandPose{});
  for (int b = 0; b < kBoneCount; ++b) inverse_bind[b] = rest.bones[b].inverse();
}

RestSkeleton HandModel::skeleton_for(const std::optional<HandShape>& requested) const {
  if (!requested) return skeleton;
  if (!shape)
    throw Error(source + ": shape parameters apply only to the parametric default model, not to "
                "an imported rig");
  if (requested->side != shape->side)
    throw Error(source + ": shape.side does not match the model's side (mirror the model first)");
  return make_rest_skeleton(*requested);
}

HandModel mirrored(const HandModel& model) {
  HandModel out = model;
  out.mesh.vertices.col(0) *= -1.0f;
  out.mesh.triangles.col(1).swap(out.mesh.triangles.col(2));
  const Side other = model.skeleton.side == Side::kRight ? Side::kLeft : Side::kRight;
  out.skeleton.side = other;
  if (out.shape) out.shape->side = other;
  out.bind();
  return out;
}

void assign_triangle_parts(HandMesh& mesh) {
  mesh.triangle_part.resize(mesh.triangles.rows());
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const uint8_t a = mesh.vertex_part[mesh.triangles(t, 0)];
    const uint8_t b = mesh.vertex_part[mesh.triangles(t, 1)];
    const uint8_t c = mesh.vertex_part[mesh.triangles(t, 2)];
    mesh.triangle_part[t] = (b == c && a != b) ? b : a;
  }
}

}  // namespace handforge::render
