#pragma once
// What the camera rays see of a triangle mesh, without a BVH: a z-buffer over the pixel centres.
// The renderer (render/raycast/renderer.h) casts one ray per pixel centre and keeps its nearest hit;
// this draws each triangle into the pixel centres its projection contains and keeps the nearest
// depth, which is the same image: a ray through pixel centre (u, v) meets a triangle in front of
// the camera exactly when (u, v) lies in the triangle's projection, at the depth z where the ray
// meets the triangle's plane n . X = n . a: z = (n . a) / (n . r) with r = ((u - cx) / fx,
// (v - cy) / fy, 1), so 1 / z is affine in (u, v) and interpolates linearly in screen space. The
// two differ only by rounding: in depth by ~1e-7 relative (Embree intersects in single precision),
// in coverage for a pixel centre within rounding of a triangle's edge.
//
// It is for the golden energy's hypotheses (render/energy/golden_energy.h, eq. 7.2): thousands of
// renders of one mesh per frame, each of a few thousand pixels, where refitting the BVH and
// tracing its rays cost more than visiting every triangle once (docs/PERFORMANCE.md, "Golden
// energy"). Depth, labels and mask only; geometry nearer than 1 mm to the camera plane is not drawn
// (a triangle crossing that plane is clipped at it).
#include <cstdint>
#include <vector>

#include "render/camera/camera.h"
#include "render/hand/hand_mesh.h"
#include <opencv2/core.hpp>


namespace handforge::render {

// Which way a mesh's triangles turn, for skipping those turned away from the camera: on a closed
// surface seen from outside, a camera ray always meets a triangle facing it first, so the others can
// go undrawn (half the triangles). Where skinning folds the surface through itself (a strongly
// flexed joint) a ray can meet the fold's inverted triangles first: there the rasterizer sees the
// surface just behind them (on the default hand 3 pixels of 4,000, 0.07 mm deeper, in one pose of
// tests/render/raster_test.cpp). Unknown (an open mesh) draws every triangle.
enum class MeshWinding { kUnknown, kOutward, kInward };  // kOutward: counter-clockwise seen from outside

// The winding of a closed, consistently oriented mesh (check_topology's watertight), else kUnknown.
MeshWinding mesh_winding(const HandMesh& mesh);

// The images a render fills (render/raycast/renderer.h's RenderOutput): H x W each, the camera's
// size, holding no return (all 0) before the mesh is drawn.
struct DepthImages {
  cv::Mat1f& depth;   // z, m, 0 = no return
  cv::Mat1b& labels;  // the part of the nearest triangle, 0 = none
  cv::Mat1b& mask;    // 255 where the label is a hand part 1..16
};

struct DrawnArea {
  cv::Rect region;       // bounds the pixel centres of the drawn triangles' projected bounding
                         // rectangles: no pixel outside it has a return
  int tested_pixels = 0; // pixel centres tested
};

class DepthRasterizer {
 public:
  // Draws the mesh into `images`: vertices #V x 3, m, camera frame; triangles #F x 3; parts #F
  // labels; winding the mesh's (mesh_winding). Not thread-safe: one rasterizer per thread (it keeps
  // its scratch between calls).
  DrawnArea draw(const VerticesF& vertices, const TrianglesI& triangles, const std::vector<uint8_t>& parts,
                 MeshWinding winding, const CameraIntrinsics& camera, const DepthImages& images);

  // A triangle corner as the fill interpolates it: pixel coordinates and 1 / z.
  struct Corner {
    double u = 0, v = 0, inverse_z = 0;
  };
  // The pixel centres a vertex's triangles may contain, the vertex's column and row rounded
  // inwards and clamped to one beyond the image (every value beyond it is as good as far), stored
  // as {first column, first row, -last column, -last row} so that a triangle's range is one minimum
  // over its vertices (floor and ceil are monotonic), computed once per vertex. A vertex nearer
  // than the near plane has first_column kBehind: its triangles are clipped.
  struct VertexBox {
    int16_t first_column = 0, first_row = 0, negated_last_column = 0, negated_last_row = 0;
  };
  static constexpr int16_t kBehind = INT16_MIN;

 private:
  std::vector<Corner> corners_;
  std::vector<VertexBox> boxes_;
};

}  // namespace handforge::render
