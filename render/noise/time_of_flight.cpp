#include "render/noise/time_of_flight.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include "render/camera/pixel_rays.h"
#include "render/noise/apply_noise.h"

namespace handforge::render {

namespace {
enum TofStream : uint64_t { kTofAxial = 0x7101 };
constexpr float kNoFarLimit = std::numeric_limits<float>::infinity();  // sub-rays search the whole scene
}  // namespace

double tof_sigma(const TofParams& params, double z) {
  return params.sigma_base_m + params.sigma_lin_m * z + params.sigma_quad_m * z * z;
}

namespace {

// Sub-ray a of a pixel side of S: offset (a + 0.5) / S - 0.5 px from the centre, and its sign.
double subray_offset(int a, int s) { return (a + 0.5) / s - 0.5; }
int subray_side(int a, int s) { return (2 * a + 1 > s) - (2 * a + 1 < s); }

// The camera with the size of the image at hand (the tables must cover every pixel of it).
CameraIntrinsics image_camera(CameraIntrinsics camera, const cv::Size& size) {
  camera.width = size.width;
  camera.height = size.height;
  return camera;
}

// The edge pixels (y * w + x) block by block, so that a packet of sub-rays covers a small patch of
// the image: in row order, one packet holds both sides of a finger and traces slower
// (docs/PERFORMANCE.md). Blocks on the image's 4x4 grid, only those meeting `region`.
std::vector<int> edge_pixels_by_block(const cv::Mat1b& edge, const cv::Rect& region) {
  std::vector<int> pixel;
  constexpr int kBlock = 4;
  const int w = edge.cols, h = edge.rows;
  const int x_end = region.x + region.width, y_end = region.y + region.height;
  for (int by = region.y - region.y % kBlock; by < y_end; by += kBlock)
    for (int bx = region.x - region.x % kBlock; bx < x_end; bx += kBlock)
      for (int y = by; y < std::min(by + kBlock, h); ++y)
        for (int x = bx; x < std::min(bx + kBlock, w); ++x)
          if (edge(y, x)) pixel.push_back(y * w + x);
  return pixel;
}

// A pixel and its neighbours (x + dx, y + dy) at [1 + dy][1 + dx]: across, outside the image or
// across an edge from the pixel; inverse, 1 / z (0 where missing or outside).
struct Neighbourhood {
  bool across[3][3];
  float inverse[3][3];
};

Neighbourhood neighbourhood(const cv::Mat1f& depth, int x, int y, double edge_jump_m) {
  Neighbourhood n;
  const float zp = depth(y, x);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int nx = x + dx, ny = y + dy;
      const bool inside = nx >= 0 && ny >= 0 && nx < depth.cols && ny < depth.rows;
      const float z = inside ? depth(ny, nx) : 0.0f;
      n.across[1 + dy][1 + dx] = !inside || depths_differ(zp, z, edge_jump_m);
      n.inverse[1 + dy][1 + dx] = z > 0.0f ? 1.0f / z : 0.0f;
    }
  return n;
}

// The S x S sub-returns of every edge pixel, pixel k's at [k S^2, (k + 1) S^2) in sub-ray order,
// each kept as u = 1 / t (0 = no return): the mix needs only u, and the interpolation of the uncast
// sub-rays works on 1 / z. The sub-rays still to cast are listed with their place and direction.
struct SubReturns {
  std::vector<float> inverse;
  std::vector<size_t> cast_into;            // for each sub-ray to cast, its place in `inverse`
  std::vector<Eigen::Vector3f> directions;  // and its direction (z = 1)
};

// Fills the sub-returns of edge pixel (x, y) from `first` on: the centre sub-ray (odd S) and the
// ones no edge separates from the pixel's surface from the depth, the others listed to cast.
void plan_pixel_subrays(const TofParams& params, const cv::Mat1f& depth, const PixelRays& subrays, int x, int y,
                        size_t first, SubReturns& r) {
  const int s = params.supersample;
  const Neighbourhood n = neighbourhood(depth, x, y, params.edge_jump_m);
  size_t i = first;
  for (int b = 0; b < s; ++b)
    for (int a = 0; a < s; ++a, ++i) {
      const int sx = subray_side(a, s), sy = subray_side(b, s);
      // The centre sub-ray (odd S) is the pixel's own camera ray: its hit is the clean depth.
      if (sx == 0 && sy == 0) {
        r.inverse[i] = n.inverse[1][1];
        continue;
      }
      // The sub-ray lies in the square of the pixel and its neighbours towards (sx, sy). If none
      // of them is across an edge, no straight edge separates it from the pixel's surface (it is
      // inside their convex hull), so it is taken from that surface: 1 / z is affine in the image
      // on a plane, so bilinear interpolation of the neighbours' 1 / z is exact there. (Beside a
      // missing pixel they are all missing: no return.)
      const bool cast = params.cast_all_subrays || n.across[1][1 + sx] || n.across[1 + sy][1] ||
                        n.across[1 + sy][1 + sx];
      if (cast) {
        r.cast_into.push_back(i);
        r.directions.emplace_back(static_cast<float>(subrays.x(x, a)), static_cast<float>(subrays.y(y, b)), 1.0f);
        continue;
      }
      const float fx = static_cast<float>(std::abs(subray_offset(a, s)));
      const float fy = static_cast<float>(std::abs(subray_offset(b, s)));
      r.inverse[i] = (1 - fx) * (1 - fy) * n.inverse[1][1] + fx * (1 - fy) * n.inverse[1][1 + sx] +
                     (1 - fx) * fy * n.inverse[1 + sy][1] + fx * fy * n.inverse[1 + sy][1 + sx];
    }
}

// The sub-returns of the edge pixels `pixel`, with the listed sub-rays not yet cast.
SubReturns plan_subrays(const TofParams& params, const cv::Mat1f& depth, const PixelRays& subrays,
                        const std::vector<int>& pixel) {
  const size_t per_pixel = static_cast<size_t>(params.supersample) * params.supersample;
  SubReturns r;
  r.inverse.assign(pixel.size() * per_pixel, 0.0f);
  r.cast_into.reserve(r.inverse.size());
  r.directions.reserve(r.inverse.size());
  for (size_t k = 0; k < pixel.size(); ++k)
    plan_pixel_subrays(params, depth, subrays, pixel[k] % depth.cols, pixel[k] / depth.cols, k * per_pixel, r);
  return r;
}

// Casts the listed sub-rays from the camera centre (one batched scene query) into their returns.
void cast_subrays(const SceneQuery& scene, SubReturns& r) {
  if (r.directions.empty()) return;
  const std::vector<Eigen::Vector3f> origins(r.directions.size(), Eigen::Vector3f::Zero());
  std::vector<float> t;
  std::vector<uint8_t> label;
  scene.intersect(origins, r.directions, 0.0f, kNoFarLimit, t, label);
  for (size_t i = 0; i < r.cast_into.size(); ++i)
    r.inverse[r.cast_into[i]] = std::isfinite(t[i]) && t[i] > 0.0f ? 1.0f / t[i] : 0.0f;
}

// The depth with each edge pixel replaced by the mix of its sub-returns `inverse` (SubReturns).
cv::Mat1f mix_subreturns(const TofParams& params, const cv::Mat1f& depth, const std::vector<int>& pixel,
                         const std::vector<float>& inverse) {
  const size_t per_pixel = static_cast<size_t>(params.supersample) * params.supersample;
  const int w = depth.cols;
  cv::Mat1f out = depth.clone();
  for (size_t k = 0; k < pixel.size(); ++k) {
    // The phase of the summed return of a pixel footprint: for small phase differences, the
    // amplitude-weighted mean of the sub-returns t_i, amplitude falling as 1 / t_i^2:
    // z = sum(t_i / t_i^2) / sum(1 / t_i^2) = sum(u_i) / sum(u_i^2). Sub-rays that hit nothing
    // return no light (they do not pull the mix towards the range limit).
    double sum = 0.0, sum_squares = 0.0;
    size_t hits = 0;
    for (const float u : std::span(inverse).subspan(k * per_pixel, per_pixel)) {
      if (!(u > 0.0f)) continue;
      sum += u;
      sum_squares += static_cast<double>(u) * u;
      ++hits;
    }
    const bool enough = hits > 0 && static_cast<double>(hits) >= params.min_return_fraction * per_pixel;
    const double z = enough ? sum / sum_squares : 0.0;
    out(pixel[k] / w, pixel[k] % w) = std::isfinite(z) ? static_cast<float>(z) : 0.0f;
  }
  return out;
}

}  // namespace

cv::Mat1f tof_flying_pixels(const TofParams& params, const CameraIntrinsics& camera,
                            const cv::Mat1f& depth, const SceneQuery& scene) {
  const int s = params.supersample;
  const cv::Rect region = edge_region(depth);
  const std::vector<int> pixel =
      edge_pixels_by_block(depth_edge_mask(depth, params.edge_jump_m, region), region);
  // Sub-ray a of a pixel side passes through offset subray_offset(a, s) from the pixel centre.
  std::vector<double> offsets(s);
  for (int a = 0; a < s; ++a) offsets[a] = subray_offset(a, s);
  const PixelRays subrays(image_camera(camera, depth.size()), 0, offsets);
  SubReturns returns = plan_subrays(params, depth, subrays, pixel);
  cast_subrays(scene, returns);
  return mix_subreturns(params, depth, pixel, returns.inverse);
}

namespace {

// The grazing test of one pixel: the angle of incidence exceeds the limit when
// |n . r| < cos_limit |n| |r| (either orientation of the normal n; r = (rx, ry, 1) the pixel's ray).
// Both sides are non-negative, so squares are compared: no square root or division per pixel.
// Zero or non-finite normals (no surface) never exceed it.
inline bool beyond_grazing(const cv::Vec3f& normal, double rx, double ry, double cos_limit_squared) {
  const double nx = normal[0], ny = normal[1], nz = normal[2];
  const double n2 = nx * nx + ny * ny + nz * nz;
  if (!(n2 > 1e-12 && n2 < INFINITY)) return false;
  const double dot = nx * rx + ny * ry + nz;
  return dot * dot < cos_limit_squared * n2 * (rx * rx + ry * ry + 1.0);
}

double cos_squared(double degrees) {
  const double c = std::cos(degrees * std::numbers::pi / 180.0);
  return c * c;
}


}  // namespace

cv::Mat1b grazing_mask(const TofParams& params, const CameraIntrinsics& camera,
                       const cv::Mat3f& normals) {
  cv::Mat1b mask(normals.size(), uchar{0});
  const double c2 = cos_squared(params.grazing_dropout_deg);
  const PixelRays rays(image_camera(camera, normals.size()));
  for (int y = 0; y < normals.rows; ++y)
    for (int x = 0; x < normals.cols; ++x)
      if (beyond_grazing(normals(y, x), rays.x(x), rays.y(y), c2)) mask(y, x) = 255;
  return mask;
}

cv::Mat1f apply_time_of_flight(const TofParams& params, const CameraIntrinsics& camera,
                               const cv::Mat1f& depth, const cv::Mat3f& normals,
                               const SceneQuery* scene, const FrameRng& rng) {
  // supersample 1: a pixel's only sub-ray is its own ray, so there is nothing to mix (and the edge
  // mask and the pass over the image would be wasted, ~0.3 ms a frame at 320x240).
  const cv::Mat1f measured = params.supersample > 1 ? tof_flying_pixels(params, camera, depth, *scene) : depth;
  // Stages 2-4 in one pass over the valid pixels: grazing dropout (little light comes back from a
  // surface seen edge-on: the amplitude test fails), axial noise, working range.
  const double c2 = cos_squared(params.grazing_dropout_deg);
  const PixelRays rays(image_camera(camera, depth.size()));
  cv::Mat1f out(depth.size(), 0.0f);
  const int w = depth.cols;
  const RngStream axial = rng.stream(kTofAxial);
  const cv::Rect valid = valid_bounds(measured);  // a hand alone covers a third of the frame or less
  tbb::parallel_for(tbb::blocked_range<int>(valid.y, valid.y + valid.height), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      const double ry = rays.y(y);
      for (int x = valid.x; x < valid.x + valid.width; ++x) {
        const double z = measured(y, x);
        if (!(z > 0.0)) continue;
        if (beyond_grazing(normals(y, x), rays.x(x), ry, c2)) continue;
        const double noisy = z + tof_sigma(params, z) * axial.normal(static_cast<uint64_t>(y) * w + x);
        const float value = std::isfinite(noisy) && noisy > 0.0 ? static_cast<float>(noisy) : 0.0f;
        if (value >= params.min_range_m && value <= params.max_range_m) out(y, x) = value;
      }
    }
  });
  return out;
}

}  // namespace handforge::render
