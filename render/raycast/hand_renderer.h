#pragma once
// One call from a hand pose to its depth / label images and joint annotations (DESIGN.md §5):
// forward kinematics -> linear blend skinning -> BVH refit -> camera rays -> labels.
#include <array>
#include <optional>

#include "render/camera/camera.h"
#include "render/hand/hand_mesh.h"
#include "render/hand/pose.h"
#include "render/hand/shape.h"
#include "render/raycast/ray_caster.h"
#include "render/raycast/renderer.h"

namespace handforge::render {

struct HandRenderOptions {
  RenderOptions render;
  // A joint counts as visible when the depth seen at its pixel is no nearer than its centre depth
  // minus (its flesh radius + this tolerance): see joint_visibility(). 10 mm absorbs the flesh
  // bulging beyond the skeleton's radius and the pixel rounding of the projection.
  double visibility_tolerance_m = 0.010;
  // Optional background plane perpendicular to the optical axis at this depth (m), label
  // kLabelSceneObject (18). Unset = no background (depth 0 around the hand).
  std::optional<double> background_depth_m;
};

struct HandRenderResult {
  RenderOutput image;
  std::array<Eigen::Vector3d, kJointCount> joints;  // xyz, m, camera frame
  // u, v in pixels (camera.h convention), d = z in mm; u, v are NaN for a joint with z <= 0
  std::array<Eigen::Vector3d, kJointCount> uvd;
  std::array<bool, kJointCount> visible;            // see joint_visibility()
};

// Per-joint visibility (the "Z-value" test of the thesis' ICVL annotation tool, §4.1.1, done
// automatically): joint j with centre z_j and flesh radius r_j is visible when it projects inside
// the image (z_j > 0) and the depth d at its nearest pixel is either missing or
// d >= z_j - (r_j + tolerance): nothing lies in front of the joint's own surface. A joint behind
// another finger sees that finger's nearer depth and is occluded.
// depth: H x W, m; joints: camera frame, m; radius: m.
std::array<bool, kJointCount> joint_visibility(const cv::Mat1f& depth, const CameraIntrinsics& camera,
                                               const std::array<Eigen::Vector3d, kJointCount>& joints,
                                               const std::array<double, kJointCount>& radius,
                                               double tolerance_m);

// Owns a hand model and a RayCaster (one per worker thread). The hand BVH is built on the first
// render and refit afterwards; the same object renders any pose, shape and camera.
class HandRenderer {
 public:
  explicit HandRenderer(HandModel model);

  // Renders `pose` (camera frame) with `shape` (parametric models only; nullopt = the bind shape).
  HandRenderResult render(const HandPose& pose, const std::optional<HandShape>& shape,
                          const CameraIntrinsics& camera, const HandRenderOptions& options = {});

  const HandModel& model() const { return model_; }
  // The scene of the last render, for noise models' extra rays.
  const SceneQuery& scene() const { return caster_; }
  RayCaster& ray_caster() { return caster_; }
  // Skinned vertices of the last render, #V x 3, m, camera frame.
  const VerticesF& posed_vertices() const { return vertices_; }

 private:
  void set_background(const std::optional<double>& depth_m);
  // `options` with per-part culling boxes of the posed hand added, when the hand is alone.
  RenderOptions culled(const RenderOptions& options) const;

  HandModel model_;
  RayCaster caster_;
  VerticesF vertices_;
  bool hand_built_ = false;
  std::optional<double> background_depth_m_;
  // Vertices of the triangles of each part label (0..17), for the per-part culling boxes.
  std::vector<std::vector<int32_t>> part_vertices_;
};

}  // namespace handforge::render
