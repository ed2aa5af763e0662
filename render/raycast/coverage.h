#pragma once
// Which pixels a triangle mesh can cover, from the projected bounding rectangles of its triangles:
// the exact culling of the renderer's rays (a ray through a pixel centre can only hit a triangle whose
// projected bounding rectangle contains that centre), and the per-row extents the structured-light
// shadow test needs (an occluder of a point on row v projects onto row v, render/noise/structured_light.h).
// At the default mesh's density (triangles of 1-3 pixels at 320x240) the covered pixels are the
// silhouette plus a fraction of a pixel; the earlier per-part boxes cast ~2x more rays.
#include <vector>

#include <opencv2/core.hpp>

#include "render/camera/camera.h"
#include "render/hand/hand_mesh.h"

namespace handforge::render {

class Coverage {
 public:
  // An empty coverage of the camera's image: no pixel covered, every row extent empty.
  explicit Coverage(const CameraIntrinsics& camera) { reset(camera); }
  // Empties it for `camera` (reusing its buffers).
  void reset(const CameraIntrinsics& camera);

  // Adds the triangles (#F x 3 indices into vertices, #V x 3 m, camera frame). A triangle with a vertex
  // at or behind the camera plane (z <= 1 mm) projects without bound: the whole image becomes covered.
  void add(const VerticesF& vertices, const TrianglesI& triangles);
  // Covers every pixel and every row extent (nothing known about the geometry).
  void cover_all();

  // H x W, 255 where a pixel centre lies in some added triangle's projected bounding rectangle.
  const cv::Mat1b& mask() const { return mask_; }
  // Bounding rectangle of the covered pixels (empty when none).
  cv::Rect bounds() const;
  // Row v's extent [min_u, max_u] (pixels, continuous) of the added triangles whose projection meets
  // the line y = v; min_u > max_u when none does. An unbounded coverage spans (-inf, +inf) on every row.
  float row_min_u(int v) const { return row_min_u_[v]; }
  float row_max_u(int v) const { return row_max_u_[v]; }
  bool unbounded() const { return unbounded_; }
  // Nearest vertex depth (m) of the added triangles; +inf when none, 0 when unbounded.
  float min_depth() const { return min_depth_; }

 private:
  CameraIntrinsics camera_;
  cv::Mat1b mask_;
  std::vector<float> row_min_u_, row_max_u_;
  int x0_, y0_, x1_, y1_;  // bounds of the covered pixels, [x0, x1) x [y0, y1)
  bool unbounded_ = false;
  float min_depth_ = 0.0f;
  // Scratch per vertex: u and the pixel-centre columns / rows its slack interval reaches.
  struct Projected {
    float u;
    int column_first, column_last, row_first, row_last;
  };
  std::vector<Projected> projected_;
};

}  // namespace handforge::render
