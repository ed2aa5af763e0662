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
  std::vector<Eigen::Vector3f> origins, directions;
  std::vector<int> pixel;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      if (!edge(y, x)) continue;
      pixel.push_back(y * depth.cols + x);
      for (int b = 0; b < s; ++b)
        for (int a = 0; a < s; ++a) {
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
  const size_t per_pixel = static_cast<size_t>(s) * s;
  for (size_t k = 0; k < pixel.size(); ++k) {
    // The phase of the summed return of a pixel footprint: for small phase differences, the
    // amplitude-weighted mean of the sub-returns; amplitude falls as 1 / t^2. Sub-rays that hit
    // nothing return no light (they do not pull the mix towards the range limit).
    double weight_sum = 0.0, weighted = 0.0;
    size_t hits = 0;
    for (size_t r = k * per_pixel; r < (k + 1) * per_pixel && r < t.size(); ++r) {
      const double ti = t[r];
      if (!(std::isfinite(ti) && ti > 0.0)) continue;
      const double wgt = 1.0 / (ti * ti);
      weight_sum += wgt;
      weighted += wgt * ti;
      ++hits;
    }
    const bool enough = hits > 0 && static_cast<double>(hits) >= params.min_return_fraction * per_pixel;
    const double z = enough ? weighted / weight_sum : 0.0;
    out(pixel[k] / depth.cols, pixel[k] % depth.cols) = std::isfinite(z) ? static_cast<float>(z) : 0.0f;
  }
  return out;
}

cv::Mat1b grazing_mask(const TofParams& params, const CameraIntrinsics& camera,
                       const cv::Mat3f& normals) {
  cv::Mat1b mask(normals.size(), uchar{0});
  const double cos_limit = std::cos(params.grazing_dropout_deg * std::numbers::pi / 180.0);
  for (int y = 0; y < normals.rows; ++y)
    for (int x = 0; x < normals.cols; ++x) {
      const cv::Vec3f& n = normals(y, x);
      const Eigen::Vector3d normal(n[0], n[1], n[2]);
      const double length = normal.norm();
      if (!(std::isfinite(length) && length > 1e-6)) continue;
      const Eigen::Vector3d view = camera.ray(x, y).normalized();
      // Either orientation of the normal: the angle to the ray is the angle of incidence.
      const double cos_incidence = std::abs(normal.dot(view)) / length;
      if (cos_incidence < cos_limit) mask(y, x) = 255;
    }
  return mask;
}

cv::Mat1f apply_time_of_flight(const TofParams& params, const CameraIntrinsics& camera,
                               const cv::Mat1f& depth, const cv::Mat3f& normals,
                               const SceneQuery* scene, const FrameRng& rng) {
  cv::Mat1f measured = scene != nullptr ? tof_flying_pixels(params, camera, depth, *scene) : depth.clone();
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
