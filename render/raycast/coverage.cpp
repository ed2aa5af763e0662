#include "render/raycast/coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  projected_.resize(2 * static_cast<size_t>(vertices.rows()));
  bool behind = false;
  float min_z = kInf;
  for (Eigen::Index i = 0; i < vertices.rows(); ++i) {
    const float z = vertices(i, 2);
    behind |= !(z > kMinZ);
    min_z = std::min(min_z, z);
    const float inv = 1.0f / z;
    projected_[2 * i] = fx * vertices(i, 0) * inv + cx;
    projected_[2 * i + 1] = fy * vertices(i, 1) * inv + cy;
  }
  if (behind) {
    cover_all();
    return;
  }
  min_depth_ = std::min(min_depth_, min_z);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    const float* a = &projected_[2 * triangles(t, 0)];
    const float* b = &projected_[2 * triangles(t, 1)];
    const float* c = &projected_[2 * triangles(t, 2)];
    const float u_lo = std::min({a[0], b[0], c[0]}), u_hi = std::max({a[0], b[0], c[0]});
    const float v_lo = std::min({a[1], b[1], c[1]}), v_hi = std::max({a[1], b[1], c[1]});
    // Pixel centres are at integer (u, v): the rows and columns inside the rectangle.
    const int ya = std::max(0, static_cast<int>(std::ceil(v_lo - kSlackPx)));
    const int yb = std::min(h - 1, static_cast<int>(std::floor(v_hi + kSlackPx)));
    if (ya > yb) continue;
    const int xa = std::max(0, static_cast<int>(std::ceil(u_lo - kSlackPx)));
    const int xb = std::min(w - 1, static_cast<int>(std::floor(u_hi + kSlackPx)));
    for (int y = ya; y <= yb; ++y) {
      row_min_u_[y] = std::min(row_min_u_[y], u_lo);
      row_max_u_[y] = std::max(row_max_u_[y], u_hi);
      if (xa <= xb) std::fill(mask_[y] + xa, mask_[y] + xb + 1, uchar{255});
    }
    if (xa > xb) continue;
    x0_ = std::min(x0_, xa), x1_ = std::max(x1_, xb + 1);
    y0_ = std::min(y0_, ya), y1_ = std::max(y1_, yb + 1);
  }
}

}  // namespace handforge::render
