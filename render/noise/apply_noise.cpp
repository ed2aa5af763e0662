#include "render/noise/apply_noise.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <string>

#include "render/error.h"
#include "render/noise/frame_rng.h"
#include "render/noise/structured_light.h"
#include "render/noise/time_of_flight.h"

namespace handforge::render {

namespace {
std::string size_text(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}
}  // namespace

void check_noise_inputs(const CameraIntrinsics& camera, const cv::Mat1f& depth,
                        const cv::Mat1b& labels, const cv::Mat3f& normals) {
  const std::string expected = std::to_string(camera.width) + "x" + std::to_string(camera.height);
  if (depth.cols != camera.width || depth.rows != camera.height)
    throw Error("noise: clean depth is " + size_text(depth) + ", expected the camera's " + expected);
  if (!labels.empty() && labels.size() != depth.size())
    throw Error("noise: labels are " + size_text(labels) + ", expected empty or " + expected);
  if (!normals.empty() && normals.size() != depth.size())
    throw Error("noise: normals are " + size_text(normals) + ", expected empty or " + expected);
}

cv::Mat1f sanitize_depth(const cv::Mat1f& depth) {
  cv::Mat1f out(depth.size());
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float z = depth(y, x);
      out(y, x) = std::isfinite(z) && z > 0.0f ? z : 0.0f;
    }
  return out;
}

cv::Mat1b depth_edge_mask(const cv::Mat1f& depth, double jump_m) {
  cv::Mat1b edge(depth.size(), uchar{0});
  const int w = depth.cols, h = depth.rows;
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < w; ++x) {
        const float z = depth(y, x);
        bool is_edge = false;
        for (int dy = -1; dy <= 1 && !is_edge; ++dy)
          for (int dx = -1; dx <= 1 && !is_edge; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            const float n = depth(ny, nx);
            if ((z > 0.0f) != (n > 0.0f))
              is_edge = true;
            else if (z > 0.0f && std::abs(static_cast<double>(n) - z) > jump_m)
              is_edge = true;
          }
        edge(y, x) = is_edge ? 255 : 0;
      }
  });
  return edge;
}

void apply_working_range(cv::Mat1f& depth, double min_m, double max_m) {
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float z = depth(y, x);
      if (!(z >= min_m && z <= max_m)) depth(y, x) = 0.0f;
    }
}

cv::Mat1f apply_noise(const NoiseModel& model, const CameraIntrinsics& camera,
                      const cv::Mat1f& clean_depth, const cv::Mat1b& labels, const cv::Mat3f& normals,
                      const SceneQuery* scene, uint64_t seed, uint64_t frame_index) {
  camera.validate();
  model.validate();
  check_noise_inputs(camera, clean_depth, labels, normals);
  const cv::Mat1f depth = sanitize_depth(clean_depth);
  const FrameRng rng(seed, frame_index);
  switch (model.kind) {
    case NoiseKind::kNone: return depth;
    case NoiseKind::kStructuredLight:
      return apply_structured_light(model.structured_light, camera, depth, scene, rng);
    case NoiseKind::kTimeOfFlight:
      return apply_time_of_flight(model.tof, camera, depth, normals, scene, rng);
  }
  throw Error("noise kind: " + std::to_string(static_cast<int>(model.kind)) +
              ", expected none, structured-light or tof");
}

}  // namespace handforge::render
