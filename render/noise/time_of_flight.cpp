#include "render/noise/time_of_flight.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "render/noise/apply_noise.h"

namespace handforge::render {

namespace {
enum TofStream : uint64_t { kTofAxial = 0x7101 };
}  // namespace

double tof_sigma(const TofParams& params, double z) {
  return params.sigma_base_m + params.sigma_lin_m * z + params.sigma_quad_m * z * z;
}

cv::Mat1f tof_flying_pixels(const TofParams& params, const CameraIntrinsics& camera,
                            const cv::Mat1f& depth, const SceneQuery& scene) {
  const int s = params.supersample;
  const cv::Mat1b edge = depth_edge_mask(depth, params.edge_jump_m);
  // With an odd supersample the centre sub-ray is the pixel's own camera ray, whose hit distance
  // is its clean depth (z = 1 rays): it is not cast again (1 / s^2 of the rays).
  const int centre = s % 2 == 1 ? (s / 2) * s + s / 2 : -1;
  std::vector<Eigen::Vector3f> origins, directions;
  std::vector<int> pixel;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      if (!edge(y, x)) continue;
      pixel.push_back(y * depth.cols + x);
      for (int b = 0; b < s; ++b)
        for (int a = 0; a < s; ++a) {
          if (b * s + a == centre) continue;
          const double u = x + (a + 0.5) / s - 0.5, v = y + (b + 0.5) / s - 0.5;
          directions.push_back(camera.ray(u, v).cast<float>());
        }
    }
  cv::Mat1f out = depth.clone();
  if (pixel.empty()) return out;
  origins.assign(directions.size(), Eigen::Vector3f::Zero());
  std::vector<float> t;
  std::vector<uint8_t> label;
  scene.intersect(origins, directions, 0.0f, std::numeric_limits<float>::infinity(), t, label);
  const size_t per_pixel = static_cast<size_t>(s) * s, cast_per_pixel = per_pixel - (centre >= 0 ? 1 : 0);
  for (size_t k = 0; k < pixel.size(); ++k) {
    // The phase of the summed return of a pixel footprint: for small phase differences, the
    // amplitude-weighted mean of the sub-returns; amplitude falls as 1 / t^2. Sub-rays that hit
    // nothing return no light (they do not pull the mix towards the range limit).
    double weight_sum = 0.0, weighted = 0.0;
    size_t hits = 0;
    auto add_return = [&](double ti) {
      if (!(std::isfinite(ti) && ti > 0.0)) return;
      const double wgt = 1.0 / (ti * ti);
      weight_sum += wgt;
      weighted += wgt * ti;
      ++hits;
    };
    const int py = pixel[k] / depth.cols, px = pixel[k] % depth.cols;
    for (size_t r = k * cast_per_pixel; r < (k + 1) * cast_per_pixel; ++r) add_return(t[r]);
    if (centre >= 0) add_return(depth(py, px));
    const bool enough = hits > 0 && static_cast<double>(hits) >= params.min_return_fraction * per_pixel;
    const double z = enough ? weighted / weight_sum : 0.0;
    out(py, px) = std::isfinite(z) ? static_cast<float>(z) : 0.0f;
  }
  return out;
}

cv::Mat1b grazing_mask(const TofParams& params, const CameraIntrinsics& camera,
                       const cv::Mat3f& normals) {
  cv::Mat1b mask(normals.size(), uchar{0});
  const double cos_limit = std::cos(params.grazing_dropout_deg * std::numbers::pi / 180.0);
  // The angle of incidence exceeds the limit when |n . r| < cos_limit |n| |r| (either orientation
  // of the normal n; r the pixel's ray); both sides are non-negative, so compare squares: no square
  // root or division per pixel (this runs on every pixel of a time-of-flight frame).
  const double c2 = cos_limit * cos_limit;
  std::vector<double> ray_x(normals.cols);  // the rays' x per column: no division per pixel
  for (int x = 0; x < normals.cols; ++x) ray_x[x] = (x - camera.cx) / camera.fx;
  for (int y = 0; y < normals.rows; ++y) {
    const double ry = (y - camera.cy) / camera.fy;
    const cv::Vec3f* row = normals[y];
    uchar* out = mask[y];
    for (int x = 0; x < normals.cols; ++x) {
      const double nx = row[x][0], ny = row[x][1], nz = row[x][2];
      const double n2 = nx * nx + ny * ny + nz * nz;
      if (!(n2 > 1e-12 && n2 < INFINITY)) continue;  // no surface (zero or non-finite normal)
      const double rx = ray_x[x];
      const double dot = nx * rx + ny * ry + nz;
      if (dot * dot < c2 * n2 * (rx * rx + ry * ry + 1.0)) out[x] = 255;
    }
  }
  return mask;
}

cv::Mat1f apply_time_of_flight(const TofParams& params, const CameraIntrinsics& camera,
                               const cv::Mat1f& depth, const cv::Mat3f& normals,
                               const SceneQuery* scene, const FrameRng& rng) {
  // supersample 1: a pixel's only sub-ray is its own ray, so there is nothing to mix (and the edge
  // mask and the pass over the image would be wasted, ~0.3 ms a frame at 320x240).
  cv::Mat1f measured =
      scene != nullptr && params.supersample > 1 ? tof_flying_pixels(params, camera, depth, *scene) : depth.clone();
  // Little light comes back from a surface seen edge-on: those pixels fail the amplitude test.
  if (!normals.empty()) measured.setTo(0.0f, grazing_mask(params, camera, normals));
  cv::Mat1f out(depth.size(), 0.0f);
  const int w = depth.cols;
  tbb::parallel_for(tbb::blocked_range<int>(0, depth.rows), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < w; ++x) {
        const double z = measured(y, x);
        if (!(z > 0.0)) continue;
        const double noisy = z + tof_sigma(params, z) * rng.normal(kTofAxial, static_cast<uint64_t>(y) * w + x);
        out(y, x) = std::isfinite(noisy) && noisy > 0.0 ? static_cast<float>(noisy) : 0.0f;
      }
  });
  apply_working_range(out, params.min_range_m, params.max_range_m);
  return out;
}

}  // namespace handforge::render
