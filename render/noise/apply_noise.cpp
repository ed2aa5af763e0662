#include "render/noise/apply_noise.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <string>
#include <vector>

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

namespace {
// 255 when a and b are on two sides of an edge: exactly one of them valid, or both valid and further
// apart than jump. Branch-free, so the row loops below vectorise (the mask runs on every pixel of
// every noisy frame, twice for structured light).
inline uchar differ(float a, float b, double jump) {
  const bool va = a > 0.0f, vb = b > 0.0f;
  const bool far = std::abs(static_cast<double>(b) - static_cast<double>(a)) > jump;
  return static_cast<uchar>(-static_cast<int>((va != vb) | (va & far)));
}
}  // namespace

cv::Mat1b depth_edge_mask(const cv::Mat1f& depth, double jump_m) {
  cv::Mat1b edge(depth.size(), uchar{0});
  const int w = depth.cols, h = depth.rows;
  if (w == 0 || h == 0) return edge;
  // Each unordered neighbour pair is tested once and marks both pixels: right, down, down-left and
  // down-right of every pixel cover all eight directions. pair_*[x] is the pair of pixel x of row y.
  std::vector<uchar> pair_right(w, 0), pair_down(w, 0), pair_down_left(w, 0), pair_down_right(w, 0);
  for (int y = 0; y < h; ++y) {
    const float* row = depth[y];
    uchar* e = edge[y];
    for (int x = 0; x + 1 < w; ++x) pair_right[x] = differ(row[x], row[x + 1], jump_m);
    e[0] |= pair_right[0];
    for (int x = 1; x < w; ++x) e[x] |= pair_right[x] | pair_right[x - 1];
    if (y + 1 == h) break;
    const float* below = depth[y + 1];
    uchar* e_below = edge[y + 1];
    for (int x = 0; x < w; ++x) pair_down[x] = differ(row[x], below[x], jump_m);
    for (int x = 1; x < w; ++x) pair_down_left[x] = differ(row[x], below[x - 1], jump_m);
    for (int x = 0; x + 1 < w; ++x) pair_down_right[x] = differ(row[x], below[x + 1], jump_m);
    for (int x = 0; x < w; ++x) e[x] |= pair_down[x] | pair_down_left[x] | pair_down_right[x];
    for (int x = 0; x < w; ++x) e_below[x] |= pair_down[x];
    for (int x = 0; x + 1 < w; ++x) e_below[x] |= pair_down_left[x + 1];
    for (int x = 1; x < w; ++x) e_below[x] |= pair_down_right[x - 1];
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
