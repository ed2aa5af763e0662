#pragma once
// Sensor noise on a clean render (docs/design.md §5; thesis §5.2 "Sensor noise", §4.2.2): the entry point
// that dispatches on NoiseModel::kind, plus the pieces both models share. Formulas and sources:
// docs/noise.md.
#include <opencv2/core.hpp>

#include <cmath>
#include <cstdint>

#include "render/camera/camera.h"
#include "render/noise/noise_model.h"
#include "render/raycast/scene_query.h"

namespace handforge::render {

// Noisy depth (m, 0 = missing, never NaN) of the clean render, same size as `clean_depth`.
//   clean_depth  camera.height x camera.width, depth z in m, 0 = no hit. Non-finite or negative
//                values are treated as missing.
//   labels       empty or the same size: part labels of the clean render. The current models derive
//                everything from depth and geometry; labels are checked for shape only, so callers
//                keep them as the clean ground truth.
//   normals      empty or the same size: unit camera-frame surface normals (zero = none); required
//                when model.needs().normals (the time-of-flight grazing-angle dropout).
//   scene        the scene the clean image was rendered from, for ray-based effects (structured-light
//                emitter shadows, time-of-flight supersampled flying pixels); required when
//                model.needs().scene, else may be null.
// Every random draw is a function of (seed, frame_index, pixel) only (frame_rng.h), so the result is
// the same bytes at any thread count. Throws Error for mismatched shapes, invalid parameters or a
// missing needed input (check_noise_inputs).
cv::Mat1f apply_noise(const NoiseModel& model, const CameraIntrinsics& camera,
                      const cv::Mat1f& clean_depth, const cv::Mat1b& labels, const cv::Mat3f& normals,
                      const SceneQuery* scene, uint64_t seed, uint64_t frame_index);

// Throws Error unless depth is camera-sized, labels / normals are empty or the same size, and the
// inputs the model needs (NoiseModel::needs) are there.
void check_noise_inputs(const NoiseModel& model, const CameraIntrinsics& camera, const cv::Mat1f& depth,
                        const cv::Mat1b& labels, const cv::Mat3f& normals, const SceneQuery* scene);

// Copy of `depth` with non-finite and negative values set to 0 (missing).
cv::Mat1f sanitize_depth(const cv::Mat1f& depth);

// Bounding rectangle of the pixels with depth > 0 (empty when none).
cv::Rect valid_bounds(const cv::Mat1f& depth);

// Whether depths a and b (m, 0 = missing) lie on two sides of an edge: exactly one of them is missing,
// or both are valid and further apart than jump_m.
inline bool depths_differ(float a, float b, double jump_m) {
  const bool va = a > 0.0f, vb = b > 0.0f;
  const bool far = std::abs(static_cast<double>(b) - static_cast<double>(a)) > jump_m;
  return (va != vb) | (va & far);
}

// 255 where a pixel lies on a depth edge: one of its 8 neighbours differs from it (depths_differ).
// Both sides of an edge are marked.
cv::Mat1b depth_edge_mask(const cv::Mat1f& depth, double jump_m);
// The pixels depth_edge_mask can mark: valid_bounds grown by one, inside the image (two missing
// pixels never differ). Empty when no pixel is valid.
cv::Rect edge_region(const cv::Mat1f& depth);
// depth_edge_mask when edge_region(depth) is already known.
cv::Mat1b depth_edge_mask(const cv::Mat1f& depth, double jump_m, const cv::Rect& region);

// 0 outside [min_m, max_m] (the sensor's working range), in place.
void apply_working_range(cv::Mat1f& depth, double min_m, double max_m);

}  // namespace handforge::render
