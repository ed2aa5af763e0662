#include "render/raycast/coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/rounding.h"

namespace handforge::render {

namespace {
// A vertex this near the camera plane (or behind it) projects to infinity or flips side.
constexpr float kMinZ = 1e-3f;
// Embree intersects in single precision: a pixel centre within this many pixels outside a triangle's
// rectangle is counted as inside, so rounding can never drop a hit (costs no extra pixels in practice).
constexpr float kSlackPx = 1e-3f;
constexpr float kInf = std::numeric_limits<float>::infinity();

}  // namespace

void Coverage::reset(const CameraIntrinsics& camera) {
  camera_ = camera;
  mask_.create(camera.height, camera.width);
  mask_.setTo(0);
  row_min_u_.assign(camera.height, kInf);
  row_max_u_.assign(camera.height, -kInf);
  x0_ = camera.width, y0_ = camera.height, x1_ = 0, y1_ = 0;
  unbounded_ = false;
  min_depth_ = kInf;
}

cv::Rect Coverage::bounds() const {
  if (x1_ <= x0_ || y1_ <= y0_) return {};
  return {x0_, y0_, x1_ - x0_, y1_ - y0_};
}

void Coverage::cover_all() {
  unbounded_ = true;
  min_depth_ = 0.0f;
  mask_.setTo(255);
  std::fill(row_min_u_.begin(), row_min_u_.end(), -kInf);
  std::fill(row_max_u_.begin(), row_max_u_.end(), kInf);
  x0_ = y0_ = 0, x1_ = camera_.width, y1_ = camera_.height;
}

void Coverage::add(const VerticesF& vertices, const TrianglesI& triangles) {
  if (unbounded_ || triangles.rows() == 0) return;
  const int w = camera_.width, h = camera_.height;
  const auto fx = static_cast<float>(camera_.fx), fy = static_cast<float>(camera_.fy);
  const auto cx = static_cast<float>(camera_.cx), cy = static_cast<float>(camera_.cy);
  // Per vertex: u, v and the first / last pixel centre column and row its slack interval reaches.
  // Since floor and ceil are monotonic, a triangle's pixel range is the min / max of its vertices'
  // (ceil(min u - s) = min ceil(u_i - s)), so the rounding is done once per vertex, not per triangle.
  const Eigen::Index n = vertices.rows();
  projected_.resize(static_cast<size_t>(n));
  bool behind = false;
  float min_z = kInf;
  for (Eigen::Index i = 0; i < n; ++i) {
    const float z = vertices(i, 2);
    behind |= !(z > kMinZ);
    min_z = std::min(min_z, z);
    const float inv = 1.0f / z;
    const float u = fx * vertices(i, 0) * inv + cx, v = fy * vertices(i, 1) * inv + cy;
    projected_[i] = {u, clamped_ceil(u - kSlackPx), clamped_floor(u + kSlackPx), clamped_ceil(v - kSlackPx),
                     clamped_floor(v + kSlackPx)};
  }
  if (behind) {
    cover_all();
    return;
  }
  min_depth_ = std::min(min_depth_, min_z);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    const Projected& a = projected_[triangles(t, 0)];
    const Projected& b = projected_[triangles(t, 1)];
    const Projected& c = projected_[triangles(t, 2)];
    // Pixel centres are at integer (u, v): the rows and columns inside the rectangle.
    const int ya = std::max(0, std::min(a.row_first, std::min(b.row_first, c.row_first)));
    const int yb = std::min(h - 1, std::max(a.row_last, std::max(b.row_last, c.row_last)));
    if (ya > yb) continue;
    const int xa = std::max(0, std::min(a.column_first, std::min(b.column_first, c.column_first)));
    const int xb = std::min(w - 1, std::max(a.column_last, std::max(b.column_last, c.column_last)));
    const float u_lo = std::min(a.u, std::min(b.u, c.u)), u_hi = std::max(a.u, std::max(b.u, c.u));
    for (int y = ya; y <= yb; ++y) {
      row_min_u_[y] = std::min(row_min_u_[y], u_lo);
      row_max_u_[y] = std::max(row_max_u_[y], u_hi);
      uchar* m = mask_[y];
      for (int x = xa; x <= xb; ++x) m[x] = 255;  // 0-3 pixels typically: no memset call
    }
    if (xa > xb) continue;
    x0_ = std::min(x0_, xa), x1_ = std::max(x1_, xb + 1);
    y0_ = std::min(y0_, ya), y1_ = std::max(y1_, yb + 1);
  }
}

}  // namespace handforge::render
