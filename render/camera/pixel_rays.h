#pragma once
// The camera rays through points of every pixel as lookup tables: the ray through
// (u + offsets[a], v + offsets[b]) is (x(u, a), y(v, b), 1), the doubles of CameraIntrinsics::ray.
// One table per image replaces two divisions per ray: the primary render (pixel centres, up to 77K
// rays at 320x240), the time-of-flight sub-rays (sub-pixel offsets) and its grazing test.
#include <vector>

#include "render/camera/camera.h"

namespace handforge::render {

// |x| and |y| of a ray (x, y, 1): valid intrinsics give at most 80 (CameraIntrinsics::validate).
inline constexpr double kMaxRaySlope = 1e4;

class PixelRays {
 public:
  // offsets: sub-pixel offsets in px ({0} = the pixel centres). `pad` extra columns and rows beyond
  // the image, so that a tile reaching over the image edge reads defined values for its unused lanes.
  // Throws Error naming the camera field when a ray's direction is not finite or steeper than
  // kMaxRaySlope (the ray caster requires finite, float-range directions).
  explicit PixelRays(const CameraIntrinsics& camera, int pad = 0, const std::vector<double>& offsets = {0.0});

  double x(int u, int a = 0) const { return x_[static_cast<size_t>(u) * n_ + a]; }  // (u + offsets[a] - cx) / fx
  double y(int v, int b = 0) const { return y_[static_cast<size_t>(v) * n_ + b]; }  // (v + offsets[b] - cy) / fy

 private:
  size_t n_;
  std::vector<double> x_, y_;
};

}  // namespace handforge::render
