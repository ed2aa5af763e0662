#pragma once
// Pinhole camera (docs/design.md §5): OpenCV frame, x right, y down, z forward. Depth is z, not range.
// Pixel convention of OpenCV and of the ICVL / NYU / MSRA label files: the centre of pixel
// (column i, row j) is at (u, v) = (i, j).
#include <Eigen/Core>
#include <string>

namespace handforge::render {

struct CameraIntrinsics {
  int width = 320;    // pixels
  int height = 240;   // pixels
  double fx = 240.99; // pixels
  double fy = 240.96; // pixels
  double cx = 160.0;  // pixels
  double cy = 120.0;  // pixels
  // The largest width and height accepted (pixels): larger than any depth sensor, small enough that
  // pixel counts and per-pixel buffers stay far from integer overflow, and that pixel indices fit
  // the rasterizer's 16 bits.
  static constexpr int kMaxSide = 16384;

  bool operator==(const CameraIntrinsics&) const = default;
  // Throws Error naming the field: sizes 1..kMaxSide, focal lengths finite and 0.05 to 1000 image
  // sizes (fx / width, fy / height), principal point finite and within a few image sizes of the image.
  void validate() const;

  // Pixel (u, v) of a camera-frame point (m); z must be > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }
  // Direction with z = 1 through pixel coordinates (u, v): the hit distance along it is depth.
  Eigen::Vector3d ray(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
  // Back-projection of (u, v) at depth z (m).
  Eigen::Vector3d unproject(double u, double v, double z) const { return ray(u, v) * z; }
};

}  // namespace handforge::render
