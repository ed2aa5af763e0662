#include "render/raycast/hand_renderer.h"

#include <cmath>

#include "core/error.h"
#include "core/stage_profile.h"
#include "render/raycast/amodal_mask.h"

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

namespace {

// The rasterizer draws the hand mesh's depth, labels and mask only (HandRenderOptions::rasterize).
void check_rasterizable(const HandRenderOptions& o) {
  const char* field = o.render.normals               ? "render.normals"
                      : o.render.triangle_ids        ? "render.triangle_ids"
                      : o.render.amodal              ? "render.amodal"
                      : o.background_depth_m         ? "background_depth_m"
                      : o.forearm                    ? "forearm"
                      : !o.clutter.empty()           ? "clutter"
                      : o.noise_queries              ? "noise_queries"
                      : o.render.coverage != nullptr ? "render.coverage"
                                                     : nullptr;
  if (field != nullptr)
    throw Error(std::string(field) + ": not drawn by the rasterizer, expected rasterize off to ray cast it");
}

}  // namespace

HandRenderer::HandRenderer(HandModel model) : model_(std::move(model)), skinner_(model_.mesh) {
  if (model_.mesh.triangle_count() == 0)
    throw Error(model_.source + ": hand model has no triangles, expected a triangle mesh");
  if (model_.mesh.triangle_part.size() != static_cast<size_t>(model_.mesh.triangle_count()))
    throw Error(model_.source + ": " + std::to_string(model_.mesh.triangle_part.size()) +
                " triangle part labels for " + std::to_string(model_.mesh.triangle_count()) +
                " triangles, expected one each");
  winding_ = mesh_winding(model_.mesh);
}

bool HandRenderer::Scene::occluder_row_extent(int v, float& lo, float& hi, float& min_depth) const {
  if (v < 0 || v >= coverage_.mask().rows) return false;
  lo = coverage_.row_min_u(v);
  hi = coverage_.row_max_u(v);
  min_depth = coverage_.min_depth();
  return true;
}

void HandRenderer::set_forearm(const std::optional<ForearmParams>& forearm,
                               const std::optional<HandShape>& shape, const HandPose& pose,
                               const PosedSkeleton& posed) {
  forearm_vertices_.resize(0, 3);
  forearm_triangles_.resize(0, 3);
  if (forearm) {
    const HandShape s = shape ? *shape : model_.shape.value_or(HandShape{});
    forearm_mesh(*forearm, s.side, s.hand_width, posed.joints[kWrist], pose.rotation, forearm_vertices_,
                 forearm_triangles_);
  }
  if (forearm_triangles_.rows() > 0)
    caster_.set_mesh(GeometryRole::kForearm, forearm_vertices_, forearm_triangles_);
  else if (caster_.has(GeometryRole::kForearm))
    caster_.clear(GeometryRole::kForearm);
}

void HandRenderer::set_clutter(const std::vector<ClutterObject>& clutter) {
  clutter_mesh(clutter, clutter_vertices_, clutter_triangles_);
  if (clutter_triangles_.rows() > 0)
    caster_.set_mesh(GeometryRole::kClutter, clutter_vertices_, clutter_triangles_);
  else if (caster_.has(GeometryRole::kClutter))
    caster_.clear(GeometryRole::kClutter);
}

void HandRenderer::fill_background(RenderOutput& image, bool normals) const {
  if (!background_depth_m_) return;
  const auto z = static_cast<float>(*background_depth_m_);
  // Clutter shares the plane's label; its hits lie in front of the plane, the plane's own hits
  // agree with z to ~1e-6 m (HandRenderOptions::clutter).
  const float clutter_below = z - 1e-3f;
  for (int v = 0; v < image.depth.rows; ++v) {
    float* depth = image.depth[v];
    uint8_t* labels = image.labels[v];
    for (int u = 0; u < image.depth.cols; ++u) {
      if (labels[u] != 0 && labels[u] != kLabelSceneObject) continue;
      if (labels[u] == kLabelSceneObject && depth[u] < clutter_below) continue;
      // The plane is perpendicular to the optical axis: every pixel ray (z = 1) meets it at t = z.
      // Pixels the rays did reach get the same exact value, so both agree to the bit.
      depth[u] = z;
      labels[u] = kLabelSceneObject;
      if (normals) image.normals(v, u) = cv::Vec3f(0.0f, 0.0f, -1.0f);
    }
  }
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
  HandRenderResult result;
  render(pose, shape, camera, options, result);
  return result;
}

void HandRenderer::render(const HandPose& pose, const std::optional<HandShape>& shape, const CameraIntrinsics& camera,
                          const HandRenderOptions& options, HandRenderResult& result) {
  camera.validate();
  options.render.validate();
  if (!(options.visibility_tolerance_m >= 0.0))
    throw Error("render.visibility_tolerance_m: " + std::to_string(options.visibility_tolerance_m) +
                ", expected >= 0 m");
  if (options.render.amodal) require_amodal_parts(model_.mesh.triangle_part, model_.source);
  if (options.rasterize) check_rasterizable(options);
  // Before the geometry changes, so that this frame's refit commits the amodal scene too.
  caster_.set_amodal_queries(options.render.amodal);
  StageScope stage(Stage::kSkinning);
  const RestSkeleton skeleton = model_.skeleton_for(shape);
  const PosedSkeleton posed = forward_kinematics(skeleton, pose);
  skinner_.skin(skin_matrices(model_, posed), vertices_);
  if (options.rasterize) {
    stage.next(Stage::kPrimaryRays);
    RenderOutput& image = result.image;
    reset_render_output(camera, RenderOptions{}, image);
    const DrawnArea drawn = rasterizer_.draw(vertices_, model_.mesh.triangles, model_.mesh.triangle_part, winding_,
                                             camera, {image.depth, image.labels, image.mask});
    image.region = drawn.region;
    image.cast_pixels = drawn.tested_pixels;
  } else {
    ray_cast(pose, shape, camera, options, posed, stage, result.image);
  }
  result.joints = posed.joints;
  for (int j = 0; j < kJointCount; ++j) {
    const Eigen::Vector3d& p = posed.joints[j];
    const Eigen::Vector2d uv = p.z() > 0.0 ? camera.project(p) : Eigen::Vector2d(NAN, NAN);
    result.uvd[j] = {uv.x(), uv.y(), p.z() * 1000.0};
  }
  result.visible = joint_visibility(result.image.depth, camera, posed.joints, skeleton.radius,
                                    options.visibility_tolerance_m);
}

void HandRenderer::ray_cast(const HandPose& pose, const std::optional<HandShape>& shape,
                            const CameraIntrinsics& camera, const HandRenderOptions& options,
                            const PosedSkeleton& posed, StageScope& stage, RenderOutput& image) {
  stage.next(Stage::kRefit);
  if (hand_built_) {
    caster_.update_vertices(GeometryRole::kHand, vertices_);
  } else {
    caster_.set_mesh(GeometryRole::kHand, vertices_, model_.mesh.triangles, model_.mesh.triangle_part);
    hand_built_ = true;
  }
  stage.next(Stage::kForearm);
  set_background(options.background_depth_m);
  set_forearm(options.forearm, shape, pose, posed);
  set_clutter(options.clutter);

  // With a background plane or noise queries, rays only where a hand, forearm or clutter triangle may cover the
  // pixel centre, the plane (perpendicular to the axis) filled in analytically around them; else
  // rays in the projected box (see HandRenderOptions::noise_queries).
  stage.next(Stage::kCoverage);
  RenderOptions render_options = options.render;
  coverage_.reset(camera);
  const bool exact = options.background_depth_m.has_value() || options.noise_queries;
  if (render_options.cull_to_bounds && render_options.coverage == nullptr && exact) {
    coverage_.add(vertices_, model_.mesh.triangles);
    coverage_.add(forearm_vertices_, forearm_triangles_);
    coverage_.add(clutter_vertices_, clutter_triangles_);
    render_options.coverage = &coverage_;
  } else {
    coverage_.cover_all();  // unknown to the scene's noise queries
  }
  stage.next(Stage::kPrimaryRays);
  render::render(caster_, camera, render_options, image);
  stage.next(Stage::kBackground);
  if (render_options.coverage == &coverage_) fill_background(image, render_options.normals);
}

}  // namespace handforge::render
