#pragma once
// Depth, part-label and mask images from a RayCaster (docs/design.md §5, thesis §4.1.1: ray casting with
// the z-value per pixel, labels "rendered without illumination" = the part id of the hit triangle).
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "render/camera/camera.h"
#include "render/raycast/coverage.h"
#include "render/raycast/ray_caster.h"

namespace handforge::render {

struct RenderOptions {
  // Worker threads over image rows: 1 = the calling thread only, 0 = TBB's default (all cores),
  // n = at most n. Images are identical at any thread count (each pixel is its own ray).
  int threads = 1;
  // Cast only the pixels inside the projected bounding box of the geometry (plus margin); others
  // cannot be hit. false casts every pixel (for tests and the naive baseline).
  bool cull_to_bounds = true;
  int margin_px = 1;  // added on each side of the culled box: covers the rounding of its corners (~1e-5 px)
  // Exact culling (with cull_to_bounds): cast only the pixels this coverage covers. It must hold
  // every triangle of the scene (HandRenderer builds it from the posed hand, forearm and
  // clutter); pixels it leaves out stay empty. Null = the projected box of all geometry.
  const Coverage* coverage = nullptr;
  bool normals = false;       // fill RenderOutput::normals
  bool triangle_ids = false;  // fill RenderOutput::triangle_ids
  bool amodal = false;        // fill RenderOutput::amodal (one occlusion query more per cast pixel;
                              // the caster must have amodal_queries(), as HandRenderer sets)
  // Unset: 4x4 tile packets, the fastest on the default mesh (RayCaster::trace_tile,
  // docs/PERFORMANCE.md); else rows traced in this mode (RayCaster::trace_row).
  std::optional<RowMode> row_mode;

  void validate() const;  // throws Error naming the field
};

struct RenderOutput {
  cv::Mat1f depth;         // H x W, z in m, 0 = no return
  cv::Mat1b labels;        // H x W, 0 background, 1-16 hand parts, 17 forearm, 18 scene objects
  cv::Mat1b mask;          // H x W, 255 where the label is a hand part 1..16, else 0
  cv::Mat3f normals;       // H x W unit geometric normals facing the camera (camera frame), 0 = none;
                           // empty unless RenderOptions::normals
  cv::Mat1i triangle_ids;  // H x W index of the hit hand-mesh triangle, -1 elsewhere (forearm
                           // mesh, scene, no hit); empty unless RenderOptions::triangle_ids
  cv::Mat_<uint16_t> amodal;  // H x W amodal part mask: bit k - 1 set when the pixel's ray crosses
                              // hand part k (1..16), visible or hidden (amodal_mask.h); empty
                              // unless RenderOptions::amodal
  cv::Rect region;         // bounding rectangle of the pixels that were cast (the culled box, the
                           // coverage's bounds, or the whole image); no ray outside it hits anything
  int cast_pixels = 0;     // rays cast (HandRenderer's rasterized renders: pixel centres tested)
};

// Pixel rectangle that contains the projection of `box` (m, camera frame), grown by margin_px and
// clipped to the image. Projects the 8 corners: when any corner has z <= 0 the projection is
// unbounded and the whole image is returned; an empty box gives an empty rectangle.
cv::Rect projected_box(const CameraIntrinsics& camera, const Eigen::AlignedBox3f& box, int margin_px);
// The same for a box of ray directions (x / z, y / z) (RayCaster::view_bounds): the pixel centres
// whose rays point into it, grown by margin_px and clipped; tighter than the 3-D box's corners.
cv::Rect projected_box(const CameraIntrinsics& camera, const Eigen::AlignedBox2f& view, int margin_px);

// `out` as the camera's images with no return anywhere: depth, labels and mask, and the normals,
// triangle ids and amodal mask that `options` asks for (the others released); buffers of the right
// size are reused.
void reset_render_output(const CameraIntrinsics& camera, const RenderOptions& options, RenderOutput& out);

// Renders the committed scene of `caster` through `camera` (validated first).
RenderOutput render(const RayCaster& caster, const CameraIntrinsics& camera,
                    const RenderOptions& options = {});
// The same into `out`, reusing its images' buffers: no allocation when they already have the
// camera's size, as for the thousands of hypotheses a PSO fit renders through one window camera.
// The images are those render() returns, byte for byte; `out`'s images must not share their
// buffers with images the caller still reads.
void render(const RayCaster& caster, const CameraIntrinsics& camera, const RenderOptions& options,
            RenderOutput& out);

}  // namespace handforge::render
