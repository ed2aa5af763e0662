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
  const double jump = jump_m;
  // An edge between a and b: exactly one of them valid, or both valid and further apart than jump.
  auto differ = [jump](float a, float b) {
    return (a > 0.0f) != (b > 0.0f) || (a > 0.0f && std::abs(static_cast<double>(b) - a) > jump);
  };
  // Each unordered neighbour pair is tested once and marks both pixels: right, down-left, down,
  // down-right of every pixel cover all eight directions.
  for (int y = 0; y < h; ++y) {
    const float* row = depth[y];
    const float* below = y + 1 < h ? depth[y + 1] : nullptr;
    uchar* e = edge[y];
    uchar* e_below = y + 1 < h ? edge[y + 1] : nullptr;
    for (int x = 0; x < w; ++x) {
      const float z = row[x];
      if (x + 1 < w && differ(z, row[x + 1])) e[x] = e[x + 1] = 255;
      if (below == nullptr) continue;
      if (x > 0 && differ(z, below[x - 1])) e[x] = e_below[x - 1] = 255;
      if (differ(z, below[x])) e[x] = e_below[x] = 255;
      if (x + 1 < w && differ(z, below[x + 1])) e[x] = e_below[x + 1] = 255;
    }
  }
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
