#include "render/raycast/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <span>
#include <vector>

#include "core/error.h"
#include "render/raycast/amodal_mask.h"

namespace handforge::render {

void RenderOptions::validate() const {
  if (threads < 0)
    throw Error("render.threads: " + std::to_string(threads) + ", expected 0 (all cores) or >= 1");
  if (margin_px < 0)
    throw Error("render.margin_px: " + std::to_string(margin_px) + ", expected >= 0");
}

namespace {

// The pixels whose centres lie in [u_lo, u_hi] x [v_lo, v_hi], grown by margin_px, clipped to the image.
cv::Rect pixel_box(const CameraIntrinsics& camera, double u_lo, double u_hi, double v_lo, double v_hi,
                   int margin_px) {
  const double lo_u = std::floor(u_lo) - margin_px, hi_u = std::ceil(u_hi) + margin_px;
  const double lo_v = std::floor(v_lo) - margin_px, hi_v = std::ceil(v_hi) + margin_px;
  const int x0 = static_cast<int>(std::clamp(lo_u, 0.0, static_cast<double>(camera.width)));
  const int x1 = static_cast<int>(std::clamp(hi_u + 1.0, 0.0, static_cast<double>(camera.width)));
  const int y0 = static_cast<int>(std::clamp(lo_v, 0.0, static_cast<double>(camera.height)));
  const int y1 = static_cast<int>(std::clamp(hi_v + 1.0, 0.0, static_cast<double>(camera.height)));
  if (x1 <= x0 || y1 <= y0) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace

cv::Rect projected_box(const CameraIntrinsics& camera, const Eigen::AlignedBox3f& box, int margin_px) {
  const cv::Rect image(0, 0, camera.width, camera.height);
  if (box.isEmpty()) return {};
  // A corner at or behind the camera plane projects to infinity (or flips side): the geometry may
  // then cover any pixel. 1 mm (as for the view bounds) keeps the division well away from zero.
  constexpr double kMinZ = RayCaster::kMinViewDepth;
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
  return pixel_box(camera, u_lo, u_hi, v_lo, v_hi, margin_px);
}

cv::Rect projected_box(const CameraIntrinsics& camera, const Eigen::AlignedBox2f& view, int margin_px) {
  if (view.isEmpty()) return {};
  // u = fx x / z + cx is increasing in x / z (fx > 0, CameraIntrinsics::validate); the margin
  // covers the float rounding of the directions (~1e-5 px).
  const Eigen::Vector2d lo = view.min().cast<double>(), hi = view.max().cast<double>();
  return pixel_box(camera, camera.fx * lo.x() + camera.cx, camera.fx * hi.x() + camera.cx,
                   camera.fy * lo.y() + camera.cy, camera.fy * hi.y() + camera.cy, margin_px);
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

// `image` of the camera's size filled with `value` (its buffer reused when it has that size), or
// released when not wanted. Assigning the value (a memset for 0, as Mat::zeros does) rather than
// setTo(), whose generic masked path costs more on these small images.
template <typename Image, typename Value>
void reset_image(Image& image, bool wanted, const CameraIntrinsics& camera, const Value& value) {
  if (!wanted) {
    image.release();
    return;
  }
  image.create(camera.height, camera.width);
  image = value;
}

// What to cast: every pixel, the projected box of all geometry, or the caller's exact coverage.
// Sets `region` to its bounds and returns the coverage's mask (null: every pixel of the region).
const cv::Mat1b* pixels_to_cast(const RayCaster& caster, const CameraIntrinsics& camera,
                               const RenderOptions& options, cv::Rect& region) {
  if (!options.cull_to_bounds) {
    region = cv::Rect(0, 0, camera.width, camera.height);
    return nullptr;
  }
  if (options.coverage == nullptr) {
    const std::optional<Eigen::AlignedBox2f> view = caster.view_bounds();
    region = view ? projected_box(camera, *view, options.margin_px)
                  : projected_box(camera, caster.bounds(), options.margin_px);
    return nullptr;
  }
  if (options.coverage->mask().cols != camera.width || options.coverage->mask().rows != camera.height)
    throw Error("render.coverage: made for another image size, expected " + std::to_string(camera.width) +
                "x" + std::to_string(camera.height));
  region = options.coverage->bounds();
  return &options.coverage->mask();
}

// Traces the cast pixels of a render in bands of rows: bands of kTileSize rows as 4x4 tiles, or
// (with a row mode) single rows in runs. Each pixel belongs to one band, so bands can be traced by
// any number of threads at once.
struct BandTracer {
  const RayCaster& caster;
  const PixelRays& rays;
  std::optional<RowMode> row_mode;
  cv::Rect region;
  const cv::Mat1b* mask;  // the pixels of the region to cast, null = all
  bool normals, triangle_ids;
  RenderOutput& out;

  int band_height() const { return row_mode ? 1 : kTileSize; }
  int band_count() const { return (region.height + band_height() - 1) / band_height(); }

  // Traces bands [band_begin, band_end); returns the number of rays cast.
  int trace(int band_begin, int band_end) const {
    int cast = 0;
    if (row_mode) {
      std::vector<RayHit> hits(region.width);
      for (int b = band_begin; b < band_end; ++b) cast += trace_row(region.y + b, hits);
    } else {
      std::array<RayHit, kTileLanes> hits;
      for (int b = band_begin; b < band_end; ++b) cast += trace_tiles(region.y + b * kTileSize, hits);
    }
    return cast;
  }

  // The 4x4 tiles of the band whose top row is v.
  int trace_tiles(int v, std::array<RayHit, kTileLanes>& hits) const {
    int cast = 0;
    for (int u0 = region.x; u0 < region.x + region.width; u0 += kTileSize) {
      const uint16_t lanes = tile_lanes(u0, v, region, mask);
      if (lanes == 0) continue;
      caster.trace_tile(rays, u0, v, lanes, hits);
      for (int k = 0; k < kTileLanes; ++k)
        if ((lanes >> k) & 1u) {
          store_hit(hits[k], u0 + k % kTileSize, v + k / kTileSize, out, rays, normals, triangle_ids);
          ++cast;
        }
      if (!out.amodal.empty()) store_amodal(u0, v, hit_lanes(lanes, hits));
    }
    return cast;
  }

  // The cast lanes whose ray hit something. A ray without a first hit crosses no triangle, so its
  // amodal bits are 0 without a query: this spares the empty tiles of the projected box.
  static uint16_t hit_lanes(uint16_t lanes, const std::array<RayHit, kTileLanes>& hits) {
    uint16_t hit = 0;
    for (int k = 0; k < kTileLanes; ++k)
      if (((lanes >> k) & 1u) && hits[k].label != 0) hit |= static_cast<uint16_t>(1u << k);
    return hit;
  }

  // The amodal part bits of the tile's given lanes (RenderOutput::amodal): pixels of the label
  // render, each ray followed through every triangle it crosses.
  void store_amodal(int u0, int v0, uint16_t lanes) const {
    if (lanes == 0) return;
    std::array<uint32_t, kTileLanes> labels;
    caster.trace_tile_labels(rays, u0, v0, lanes, labels);
    for (int k = 0; k < kTileLanes; ++k)
      if ((lanes >> k) & 1u) out.amodal(v0 + k / kTileSize, u0 + k % kTileSize) = amodal_bits(labels[k]);
  }

  // Row v: the whole region row, or each run of the mask on it. hits: region.width entries.
  int trace_row(int v, std::vector<RayHit>& hits) const {
    int cast = 0;
    const int x_end = region.x + region.width;
    for (int x0 = region.x; x0 < x_end;) {
      int x1 = x_end;
      if (mask != nullptr) {
        const uint8_t* m = mask->ptr<uint8_t>(v);
        while (x0 < x_end && m[x0] == 0) ++x0;
        if (x0 == x_end) break;
        x1 = x0;
        while (x1 < x_end && m[x1] != 0) ++x1;
      }
      const std::span<RayHit> run = std::span(hits).first(static_cast<size_t>(x1 - x0));
      caster.trace_row(rays, v, x0, *row_mode, run);
      for (int k = 0; k < x1 - x0; ++k) store_hit(run[k], x0 + k, v, out, rays, normals, triangle_ids);
      // A row run as the top row of tiles: lanes 0..3 are the first row of a tile.
      if (!out.amodal.empty())
        for (int x = x0; x < x1; x += kTileSize)
          store_amodal(x, v, static_cast<uint16_t>((1u << std::min(kTileSize, x1 - x)) - 1u));
      cast += x1 - x0;
      x0 = x1;
    }
    return cast;
  }
};

// Calls trace(begin, end) over bands [0, bands) on `threads` threads (RenderOptions::threads),
// in chunks of at least `grain` bands. The partition cannot change the image: each pixel is written
// by exactly one band.
template <typename Trace>
void for_bands(int threads, int bands, int grain, Trace&& trace) {
  if (threads == 1) {
    trace(0, bands);
    return;
  }
  auto parallel = [&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, bands, grain),
                      [&](const tbb::blocked_range<int>& r) { trace(r.begin(), r.end()); });
  };
  if (threads == 0) {
    parallel();
  } else {
    tbb::task_arena arena(threads);
    arena.execute(parallel);
  }
}

}  // namespace

void reset_render_output(const CameraIntrinsics& camera, const RenderOptions& options, RenderOutput& out) {
  reset_image(out.depth, true, camera, 0.0f);
  reset_image(out.labels, true, camera, uint8_t{0});
  reset_image(out.mask, true, camera, uint8_t{0});
  reset_image(out.normals, options.normals, camera, cv::Vec3f(0, 0, 0));
  reset_image(out.triangle_ids, options.triangle_ids, camera, -1);
  reset_image(out.amodal, options.amodal, camera, uint16_t{0});
  out.region = cv::Rect();
  out.cast_pixels = 0;
}

RenderOutput render(const RayCaster& caster, const CameraIntrinsics& camera,
                    const RenderOptions& options) {
  RenderOutput out;
  render(caster, camera, options, out);
  return out;
}

void render(const RayCaster& caster, const CameraIntrinsics& camera, const RenderOptions& options,
            RenderOutput& out) {
  camera.validate();
  options.validate();
  reset_render_output(camera, options, out);
  const cv::Mat1b* mask = pixels_to_cast(caster, camera, options, out.region);
  if (out.region.empty()) return;
  const PixelRays rays(camera, kTileSize);
  const BandTracer tracer{caster, rays, options.row_mode, out.region, mask, options.normals,
                          options.triangle_ids, out};
  std::atomic<int> cast{0};
  for_bands(options.threads, tracer.band_count(), options.row_mode ? 4 : 1,
            [&](int band_begin, int band_end) { cast += tracer.trace(band_begin, band_end); });
  out.cast_pixels = cast;
}

}  // namespace handforge::render
