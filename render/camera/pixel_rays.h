#pragma once
// The camera rays through the pixel centres as lookup tables: the ray of pixel (u, v) is
// (x[u], y[v], 1), CameraIntrinsics::ray(u, v) rounded to float. A 320x240 render casts up to
// 77K rays; the tables take the two divisions per ray out of the tracing loop.
#include <vector>

#include "render/camera/camera.h"

namespace handforge::render {

struct PixelRays {
  // Tables padded by `pad` entries beyond the image, so that a tile reaching over the image edge
  // reads defined values for its unused lanes.
  explicit PixelRays(const CameraIntrinsics& camera, int pad = 0);

  std::vector<float> x;  // width + pad entries: (u - cx) / fx
  std::vector<float> y;  // height + pad entries: (v - cy) / fy
};

}  // namespace handforge::render
