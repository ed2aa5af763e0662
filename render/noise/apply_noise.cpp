#include "render/noise/apply_noise.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "render/noise/frame_rng.h"
#include "render/noise/structured_light.h"
#include "render/noise/time_of_flight.h"

namespace handforge::render {

namespace {
std::string size_text(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}
}  // namespace

void check_noise_inputs(const NoiseModel& model, const CameraIntrinsics& camera, const cv::Mat1f& depth,
                        const cv::Mat1b& labels, const cv::Mat3f& normals, const SceneQuery* scene) {
  const std::string expected = std::to_string(camera.width) + "x" + std::to_string(camera.height);
  if (depth.cols != camera.width || depth.rows != camera.height)
    throw Error("noise: clean depth is " + size_text(depth) + ", expected the camera's " + expected);
  if (!labels.empty() && labels.size() != depth.size())
    throw Error("noise: labels are " + size_text(labels) + ", expected empty or " + expected);
  if (!normals.empty() && normals.size() != depth.size())
    throw Error("noise: normals are " + size_text(normals) + ", expected empty or " + expected);
  const NoiseInputs needs = model.needs();
  const std::string kind(noise_kind_name(model.kind));
  if (needs.normals && normals.empty())
    throw Error("noise " + kind + ": normals are empty, expected the render's surface normals "
                "(RenderOptions::normals, as NoiseModel::needs asks)");
  if (needs.scene && scene == nullptr)
    throw Error("noise " + kind + ": scene is null, expected the scene the depth was rendered from "
                "(as NoiseModel::needs asks)");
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
// 255 when a and b are on two sides of an edge. Branch-free, so the row loops below vectorise (the
// mask runs on every pixel of every noisy frame, twice for structured light).
inline uchar differ(float a, float b, double jump) {
  return static_cast<uchar>(-static_cast<int>(depths_differ(a, b, jump)));
}
}  // namespace

cv::Rect valid_bounds(const cv::Mat1f& depth) {
  int x0 = depth.cols, x1 = 0, y0 = depth.rows, y1 = 0;
  for (int y = 0; y < depth.rows; ++y) {
    const float* row = depth[y];
    // Most rows of a hand alone hold no valid pixel: a branch-free test first (it vectorises).
    int any = 0;
    for (int x = 0; x < depth.cols; ++x) any |= row[x] > 0.0f;
    if (!any) continue;
    int first = 0;
    while (!(row[first] > 0.0f)) ++first;
    int last = depth.cols - 1;
    while (!(row[last] > 0.0f)) --last;
    x0 = std::min(x0, first);
    x1 = std::max(x1, last + 1);
    y0 = std::min(y0, y);
    y1 = y + 1;
  }
  return x1 > x0 ? cv::Rect(x0, y0, x1 - x0, y1 - y0) : cv::Rect();
}

cv::Rect edge_region(const cv::Mat1f& depth) {
  const cv::Rect valid = valid_bounds(depth);
  if (valid.empty()) return {};
  return cv::Rect(valid.x - 1, valid.y - 1, valid.width + 2, valid.height + 2) & cv::Rect(0, 0, depth.cols, depth.rows);
}

cv::Mat1b depth_edge_mask(const cv::Mat1f& depth, double jump_m) {
  return depth_edge_mask(depth, jump_m, edge_region(depth));
}

cv::Mat1b depth_edge_mask(const cv::Mat1f& depth, double jump_m, const cv::Rect& region) {
  cv::Mat1b edge(depth.size(), uchar{0});
  // Two missing pixels never differ, so only pairs with a valid pixel can mark: the valid pixels'
  // bounding box grown by one (a hand alone fills a third of a 320x240 frame or less).
  if (region.empty()) return edge;
  const int x0 = region.x, x1 = region.x + region.width, y0 = region.y, y1 = region.y + region.height;
  // Each unordered neighbour pair is tested once and marks both pixels: right, down, down-left and
  // down-right of every pixel cover all eight directions. pair_*[x] is the pair of pixel x of row y.
  const int w = depth.cols;
  std::vector<uchar> pair_right(w, 0), pair_down(w, 0), pair_down_left(w, 0), pair_down_right(w, 0);
  for (int y = y0; y < y1; ++y) {
    const float* row = depth[y];
    uchar* e = edge[y];
    for (int x = x0; x + 1 < x1; ++x) pair_right[x] = differ(row[x], row[x + 1], jump_m);
    e[x0] |= pair_right[x0];
    for (int x = x0 + 1; x < x1; ++x) e[x] |= pair_right[x] | pair_right[x - 1];
    if (y + 1 == y1) break;
    const float* below = depth[y + 1];
    uchar* e_below = edge[y + 1];
    for (int x = x0; x < x1; ++x) pair_down[x] = differ(row[x], below[x], jump_m);
    for (int x = x0 + 1; x < x1; ++x) pair_down_left[x] = differ(row[x], below[x - 1], jump_m);
    for (int x = x0; x + 1 < x1; ++x) pair_down_right[x] = differ(row[x], below[x + 1], jump_m);
    for (int x = x0; x < x1; ++x) e[x] |= pair_down[x] | pair_down_left[x] | pair_down_right[x];
    for (int x = x0; x < x1; ++x) e_below[x] |= pair_down[x];
    for (int x = x0; x + 1 < x1; ++x) e_below[x] |= pair_down_left[x + 1];
    for (int x = x0 + 1; x < x1; ++x) e_below[x] |= pair_down_right[x - 1];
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
  check_noise_inputs(model, camera, clean_depth, labels, normals, scene);
  const cv::Mat1f depth = sanitize_depth(clean_depth);
  const FrameRng rng(seed, frame_index);
  switch (model.kind) {
    case NoiseKind::kNone: return depth;
    case NoiseKind::kStructuredLight:
      return apply_structured_light(model.structured_light, camera, depth, *scene, rng);
    case NoiseKind::kTimeOfFlight:
      return apply_time_of_flight(model.tof, camera, depth, normals, scene, rng);
  }
  throw Error("noise kind: " + std::to_string(static_cast<int>(model.kind)) +
              ", expected none, structured-light or tof");
}

}  // namespace handforge::render
