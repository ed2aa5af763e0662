#include "render/raycast/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <vector>

#include "core/error.h"

namespace handforge::render {

void RenderOptions::validate() const {
  if (threads < 0)
    throw Error("render.threads: " + std::to_string(threads) + ", expected 0 (all cores) or >= 1");
  if (margin_px < 0)
    throw Error("render.margin_px: " + std::to_string(margin_px) + ", expected >= 0");
}

cv::Rect projected_box(const CameraIntrinsics& camera, const Eigen::AlignedBox3f& box, int margin_px) {
  const cv::Rect image(0, 0, camera.width, camera.height);
  if (box.isEmpty()) return {};
  // A corner at or behind the camera plane projects to infinity (or flips side): the geometry may
  // then cover any pixel. 1 mm keeps the division well away from zero.
  constexpr double kMinZ = 1e-3;
  double u_lo = INFINITY, u_hi = -INFINITY, v_lo = INFINITY, v_hi = -INFINITY;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p = box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(c)).cast<double>();
    if (p.z() <= kMinZ) return image;
    const Eigen::Vector2d uv = camera.project(p);
    u_lo = std::min(u_lo, uv.x());
    u_hi = std::max(u_hi, uv.x());
    v_lo = std::min(v_lo, uv.y());
    v_hi = std::max(v_hi, uv.y());
  }
  // The projection of a box in front of the camera is the convex hull of its projected corners, so
  // every pixel centre whose ray meets the geometry lies in [u_lo, u_hi] x [v_lo, v_hi].
  const double lo_u = std::floor(u_lo) - margin_px, hi_u = std::ceil(u_hi) + margin_px;
  const double lo_v = std::floor(v_lo) - margin_px, hi_v = std::ceil(v_hi) + margin_px;
  const int x0 = static_cast<int>(std::clamp(lo_u, 0.0, static_cast<double>(camera.width)));
  const int x1 = static_cast<int>(std::clamp(hi_u + 1.0, 0.0, static_cast<double>(camera.width)));
  const int y0 = static_cast<int>(std::clamp(lo_v, 0.0, static_cast<double>(camera.height)));
  const int y1 = static_cast<int>(std::clamp(hi_v + 1.0, 0.0, static_cast<double>(camera.height)));
  if (x1 <= x0 || y1 <= y0) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

namespace {

// Writes one traced pixel into the images.
void store_hit(const RayHit& h, int u, int v, RenderOutput& out, const PixelRays& rays, bool normals,
               bool triangle_ids) {
  if (h.label == 0) return;
  out.depth(v, u) = h.t;
  out.labels(v, u) = h.label;
  out.mask(v, u) = (h.label >= 1 && h.label < kPartForearm) ? 255 : 0;
  if (normals) {
    Eigen::Vector3f n = h.normal.normalized();
    const Eigen::Vector3f dir(static_cast<float>(rays.x(u)), static_cast<float>(rays.y(v)), 1.0f);
    if (n.dot(dir) > 0.0f) n = -n;  // face the camera: winding-independent
    out.normals(v, u) = cv::Vec3f(n.x(), n.y(), n.z());
  }
  if (triangle_ids && h.role == static_cast<int8_t>(GeometryRole::kHand)) out.triangle_ids(v, u) = h.triangle;
}

// The lanes of the 4x4 tile at (u0, v0) to cast: pixels inside `region` and, if given, the mask.
uint16_t tile_lanes(int u0, int v0, const cv::Rect& region, const cv::Mat1b* mask) {
  const int w = std::min(kTileSize, region.x + region.width - u0);
  const int h = std::min(kTileSize, region.y + region.height - v0);
  uint16_t lanes = 0;
  for (int dv = 0; dv < h; ++dv) {
    const uint8_t* m = mask != nullptr ? mask->ptr<uint8_t>(v0 + dv) + u0 : nullptr;
    for (int du = 0; du < w; ++du)
      if (m == nullptr || m[du] != 0) lanes |= static_cast<uint16_t>(1u << (dv * kTileSize + du));
  }
  return lanes;
}

}  // namespace

RenderOutput render(const RayCaster& caster, const CameraIntrinsics& camera,
                    const RenderOptions& options) {
  camera.validate();
  options.validate();
  RenderOutput out;
  out.depth = cv::Mat1f::zeros(camera.height, camera.width);
  out.labels = cv::Mat1b::zeros(camera.height, camera.width);
  out.mask = cv::Mat1b::zeros(camera.height, camera.width);
  if (options.normals) out.normals = cv::Mat3f(camera.height, camera.width, cv::Vec3f(0, 0, 0));
  if (options.triangle_ids) out.triangle_ids = cv::Mat1i(camera.height, camera.width, -1);
  // What to cast: every pixel, the projected box of all geometry, or the caller's exact coverage.
  const cv::Mat1b* mask = nullptr;
  if (!options.cull_to_bounds) {
    out.region = cv::Rect(0, 0, camera.width, camera.height);
  } else if (options.coverage == nullptr) {
    out.region = projected_box(camera, caster.bounds(), options.margin_px);
  } else {
    if (options.coverage->mask().cols != camera.width || options.coverage->mask().rows != camera.height)
      throw Error("render.coverage: made for another image size, expected " + std::to_string(camera.width) +
                  "x" + std::to_string(camera.height));
    mask = &options.coverage->mask();
    out.region = options.coverage->bounds();
  }
  const cv::Rect region = out.region;
  if (region.empty()) return out;

  const bool normals = options.normals, triangle_ids = options.triangle_ids;
  const PixelRays rays(camera, kTileSize);
  // Work comes in bands: bands of 4 rows traced as 4x4 tiles, or single rows traced in runs.
  const bool tiles = options.mode == TraceMode::kTile4x4;
  const int band_height = tiles ? kTileSize : 1;
  const int bands = (region.height + band_height - 1) / band_height;
  std::atomic<int> cast{0};
  auto trace_bands = [&](int band_begin, int band_end) {
    std::vector<RayHit> hits(std::max(region.width, kTileLanes));
    int n = 0;
    const int x_end = region.x + region.width;
    for (int b = band_begin; b < band_end; ++b) {
      const int v = region.y + b * band_height;
      if (tiles) {
        for (int u0 = region.x; u0 < x_end; u0 += kTileSize) {
          const uint16_t lanes = tile_lanes(u0, v, region, mask);
          if (lanes == 0) continue;
          caster.trace_tile(rays, u0, v, lanes, hits.data());
          for (int k = 0; k < kTileLanes; ++k)
            if ((lanes >> k) & 1u) {
              store_hit(hits[k], u0 + k % kTileSize, v + k / kTileSize, out, rays, normals, triangle_ids);
              ++n;
            }
        }
        continue;
      }
      for (int x0 = region.x; x0 < x_end;) {
        // The next run of pixels to cast on this row: the whole region row, or a run of the mask.
        int x1 = x_end;
        if (mask != nullptr) {
          const uint8_t* m = mask->ptr<uint8_t>(v);
          while (x0 < x_end && m[x0] == 0) ++x0;
          if (x0 == x_end) break;
          x1 = x0;
          while (x1 < x_end && m[x1] != 0) ++x1;
        }
        caster.trace_row(rays, v, x0, x1 - x0, options.mode, hits.data());
        for (int k = 0; k < x1 - x0; ++k) store_hit(hits[k], x0 + k, v, out, rays, normals, triangle_ids);
        n += x1 - x0;
        x0 = x1;
      }
    }
    cast += n;
  };
  if (options.threads == 1) {
    trace_bands(0, bands);
    out.cast_pixels = cast;
    return out;
  }
  // Bands are independent and each pixel is written by exactly one task, so the partition (and the
  // thread count) cannot change the image.
  auto parallel = [&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, bands, tiles ? 1 : 4),
                      [&](const tbb::blocked_range<int>& r) { trace_bands(r.begin(), r.end()); });
  };
  if (options.threads == 0) {
    parallel();
  } else {
    tbb::task_arena arena(options.threads);
    arena.execute(parallel);
  }
  out.cast_pixels = cast;
  return out;
}

}  // namespace handforge::render
