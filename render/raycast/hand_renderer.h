#pragma once
// One call from a hand pose to its depth / label images and joint annotations (docs/design.md §5):
// forward kinematics -> linear blend skinning -> BVH refit -> camera rays -> labels.
#include <array>
#include <optional>

#include "core/stage_profile.h"
#include "render/camera/camera.h"
#include "render/hand/hand_mesh.h"
#include "render/hand/kinematics.h"
#include "render/hand/pose.h"
#include "render/hand/shape.h"
#include "render/hand/skinning.h"
#include "render/raycast/clutter.h"
#include "render/raycast/coverage.h"
#include "render/raycast/forearm.h"
#include "render/raycast/ray_caster.h"
#include "render/raster/depth_rasterizer.h"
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
  // Optional forearm capsule beyond the mesh's stub (render/raycast/forearm.h), label 17.
  std::optional<ForearmParams> forearm;
  // Objects near the hand (render/raycast/clutter.h), label kLabelSceneObject (18); empty = none.
  // They must lie in front of the background plane: a surface within 1 mm of it is drawn as the plane.
  std::vector<ClutterObject> clutter;
  // The caller will apply a noise model that asks scene() where the occluders lie on an image row
  // (NoiseInputs::occluder_extents: structured light's shadow rays). Rays are then cast by the
  // exact per-triangle coverage, which also yields those extents, as they are with a background
  // plane (filled analytically around the coverage). Otherwise rays are cast in the projected box of
  // the geometry: for a hand alone that is faster, because building the coverage (~540 us at
  // 320x240) costs more than the rays it saves.
  bool noise_queries = false;
  // Draw the hand by z-buffering its triangles at the pixel centres (render/raster/depth_rasterizer.h)
  // instead of casting rays: the same depth, labels and mask up to rounding, with no BVH to refit.
  // Faster for the golden energy's hypotheses; depth, labels and mask of the hand mesh only (no
  // normals, triangle ids, amodal masks, forearm, background or noise queries).
  bool rasterize = false;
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
  // Not copyable or movable: the scene refers to the caster and the coverage it owns.
  HandRenderer(const HandRenderer&) = delete;
  HandRenderer& operator=(const HandRenderer&) = delete;

  // Renders `pose` (camera frame) with `shape` (parametric models only; nullopt = the bind shape).
  HandRenderResult render(const HandPose& pose, const std::optional<HandShape>& shape,
                          const CameraIntrinsics& camera, const HandRenderOptions& options = {});
  // The same into `result`, reusing its images' buffers (render::render into an output: no
  // allocation per hypothesis of a fit).
  void render(const HandPose& pose, const std::optional<HandShape>& shape, const CameraIntrinsics& camera,
              const HandRenderOptions& options, HandRenderResult& result);

  const HandModel& model() const { return model_; }
  // The scene of the last ray-cast render (a rasterized one leaves it as it was), for noise models'
  // extra rays; knows the occluders' row extents in that render's image.
  const SceneQuery& scene() const { return scene_; }
  RayCaster& ray_caster() { return caster_; }
  // Skinned vertices of the last render, #V x 3, m, camera frame.
  const VerticesF& posed_vertices() const { return vertices_; }

 private:
  // The caster plus the coverage of the last render (hand, forearm and clutter).
  class Scene : public SceneQuery {
   public:
    Scene(const RayCaster& caster, const Coverage& coverage) : caster_(caster), coverage_(coverage) {}
    void intersect(const std::vector<Eigen::Vector3f>& origins, const std::vector<Eigen::Vector3f>& directions,
                   float t_near, float t_far, std::vector<float>& t, std::vector<uint8_t>& label) const override {
      caster_.intersect(origins, directions, t_near, t_far, t, label);
    }
    bool occluder_row_extent(int v, float& lo, float& hi, float& min_depth) const override;

   private:
    const RayCaster& caster_;
    const Coverage& coverage_;
  };

  // Refit, forearm, background, clutter, coverage and rays of render(), each charged to its stage.
  void ray_cast(const HandPose& pose, const std::optional<HandShape>& shape, const CameraIntrinsics& camera,
                const HandRenderOptions& options, const PosedSkeleton& posed, StageScope& stage,
                RenderOutput& image);
  void set_background(const std::optional<double>& depth_m);
  void set_forearm(const std::optional<ForearmParams>& forearm, const std::optional<HandShape>& shape,
                   const HandPose& pose, const PosedSkeleton& posed);
  void set_clutter(const std::vector<ClutterObject>& clutter);
  // Pixels the rays cannot reach show the background plane: the renderer only casts the coverage.
  void fill_background(RenderOutput& image, bool normals) const;

  HandModel model_;
  RayCaster caster_;
  DepthRasterizer rasterizer_;
  MeshWinding winding_;  // of model_.mesh, for the rasterizer
  Skinner skinner_;      // of model_.mesh
  VerticesF vertices_;
  bool hand_built_ = false;
  std::optional<double> background_depth_m_;
  VerticesF forearm_vertices_;
  TrianglesI forearm_triangles_;
  VerticesF clutter_vertices_;
  TrianglesI clutter_triangles_;
  Coverage coverage_{CameraIntrinsics{}};
  Scene scene_{caster_, coverage_};
};

}  // namespace handforge::render
