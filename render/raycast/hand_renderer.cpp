#include "render/raycast/hand_renderer.h"

#include <cmath>

#include "render/error.h"
#include "render/hand/skinning.h"

namespace handforge::render {

std::array<bool, kJointCount> joint_visibility(const cv::Mat1f& depth, const CameraIntrinsics& camera,
                                               const std::array<Eigen::Vector3d, kJointCount>& joints,
                                               const std::array<double, kJointCount>& radius,
                                               double tolerance_m) {
  std::array<bool, kJointCount> visible{};
  for (int j = 0; j < kJointCount; ++j) {
    const Eigen::Vector3d& p = joints[j];
    if (!(p.z() > 0.0)) continue;
    const Eigen::Vector2d uv = camera.project(p);
    const double u = std::round(uv.x()), v = std::round(uv.y());
    if (!(u >= 0 && v >= 0 && u < depth.cols && v < depth.rows)) continue;
    const float d = depth(static_cast<int>(v), static_cast<int>(u));
    visible[j] = d == 0.0f || d >= p.z() - (radius[j] + tolerance_m);
  }
  return visible;
}

HandRenderer::HandRenderer(HandModel model) : model_(std::move(model)) {
  if (model_.mesh.triangle_count() == 0)
    throw Error(model_.source + ": hand model has no triangles, expected a triangle mesh");
  if (model_.mesh.triangle_part.size() != static_cast<size_t>(model_.mesh.triangle_count()))
    throw Error(model_.source + ": " + std::to_string(model_.mesh.triangle_part.size()) +
                " triangle part labels for " + std::to_string(model_.mesh.triangle_count()) +
                " triangles, expected one each");
  part_vertices_.resize(kPartCount + 1);
  std::vector<std::vector<bool>> seen(kPartCount + 1);
  for (int t = 0; t < model_.mesh.triangle_count(); ++t) {
    const int part = std::min<int>(model_.mesh.triangle_part[t], kPartCount);
    if (seen[part].empty()) seen[part].assign(model_.mesh.vertex_count(), false);
    for (int k = 0; k < 3; ++k) {
      const int32_t v = model_.mesh.triangles(t, k);
      if (!seen[part][v]) seen[part][v] = true, part_vertices_[part].push_back(v);
    }
  }
}

RenderOptions HandRenderer::culled(const RenderOptions& options) const {
  // One box per part, each around whole triangles of that part, so together they contain every
  // hand triangle; only worth it (and only exact) when the hand is all there is in the scene.
  if (!options.cull_to_bounds || !options.cull_boxes.empty() || caster_.has(GeometryRole::kScene) ||
      caster_.has(GeometryRole::kForearm))
    return options;
  RenderOptions out = options;
  for (const auto& vertices : part_vertices_) {
    if (vertices.empty()) continue;
    Eigen::AlignedBox3f box;
    box.setEmpty();
    for (const int32_t v : vertices) box.extend(vertices_.row(v).transpose());
    out.cull_boxes.push_back(box);
  }
  return out;
}

void HandRenderer::set_background(const std::optional<double>& depth_m) {
  if (depth_m == background_depth_m_) return;
  if (depth_m) {
    if (!std::isfinite(*depth_m) || *depth_m <= 0.0)
      throw Error("render.background_depth_m: " + std::to_string(*depth_m) + ", expected > 0 m");
    VerticesF v;
    TrianglesI f;
    // 1 km wide: covers the field of view of any preset at any plausible background depth.
    make_depth_plane(*depth_m, 500.0, v, f);
    caster_.set_mesh(GeometryRole::kScene, v, f);
  } else {
    caster_.clear(GeometryRole::kScene);
  }
  background_depth_m_ = depth_m;
}

HandRenderResult HandRenderer::render(const HandPose& pose, const std::optional<HandShape>& shape,
                                      const CameraIntrinsics& camera,
                                      const HandRenderOptions& options) {
  camera.validate();
  options.render.validate();
  if (!(options.visibility_tolerance_m >= 0.0))
    throw Error("render.visibility_tolerance_m: " + std::to_string(options.visibility_tolerance_m) +
                ", expected >= 0 m");
  const RestSkeleton skeleton = model_.skeleton_for(shape);
  const PosedSkeleton posed = forward_kinematics(skeleton, pose);
  skin(model_.mesh, skin_matrices(model_, posed), vertices_);
  if (hand_built_) {
    caster_.update_vertices(GeometryRole::kHand, vertices_);
  } else {
    caster_.set_mesh(GeometryRole::kHand, vertices_, model_.mesh.triangles, model_.mesh.triangle_part);
    hand_built_ = true;
  }
  set_background(options.background_depth_m);

  HandRenderResult result;
  result.image = render::render(caster_, camera, culled(options.render));
  result.joints = posed.joints;
  for (int j = 0; j < kJointCount; ++j) {
    const Eigen::Vector3d& p = posed.joints[j];
    const Eigen::Vector2d uv = p.z() > 0.0 ? camera.project(p) : Eigen::Vector2d(NAN, NAN);
    result.uvd[j] = {uv.x(), uv.y(), p.z() * 1000.0};
  }
  result.visible = joint_visibility(result.image.depth, camera, posed.joints, skeleton.radius,
                                    options.visibility_tolerance_m);
  return result;
}

}  // namespace handforge::render
