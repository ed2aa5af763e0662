#pragma once
// The forest's split feature: a depth-normalised two-pixel difference (thesis eq. 3.12, Shotton et
// al. 2011),
//     f(x | u, v) = I(x + u / z_ref) - I(x + v / z_ref),
// where the normalising depth z_ref is either the depth at the sample pixel itself (eq. 3.12: the
// patch and segmentation forests) or the depth of the hand's centre of mass (eq. 6.3: the holistic
// forest and, later, LRF / HSF, where "normalising by the centroid avoids error accumulation").
// Which one is a property of how samples are made (FeaturePoint), not of the feature, so one
// evaluator serves both.
//
// Offsets are stored in metres in the plane of the reference depth and turned into pixels with the
// camera's focal lengths: pixel offset = offset_m * f / z_ref. This equals the thesis' pixel-metre
// offsets times 1 / f, and makes a model independent of the focal length it was trained with.
#include <cmath>

#include "estimator/forest/depth_image.h"
#include "generator/sampling/random.h"
#include "render/camera/camera.h"

namespace handforge::estimator {

enum class FeatureNormalisation : uint8_t {
  kPixelDepth = 0,     // eq. 3.12: z_ref = depth at the sample pixel
  kCentroidDepth = 1,  // eq. 6.3: z_ref = depth of the hand centroid
};

// Where a feature is evaluated: the sample pixel, the pixels per metre at the reference depth and
// the in-plane rotation of the probes. HSF nodes read their probes in the frame of the parent bone
// (thesis §7.6.3, docs/estimators.md "Hierarchical sampling forests"); every other forest keeps
// the identity, for which the rotated offset is the offset bit for bit (1 * a - 0 * b = a).
struct FeaturePoint {
  float u = 0, v = 0;        // pixel (centre convention of render/camera/camera.h)
  float px_per_m_u = 0;      // fx / z_ref
  float px_per_m_v = 0;      // fy / z_ref
  float cos_a = 1, sin_a = 0;  // probe offset (a, b) is read at (cos a - sin b, sin a + cos b)
};

inline FeaturePoint feature_point(double u, double v, double z_ref_m, const render::CameraIntrinsics& camera) {
  return {static_cast<float>(u), static_cast<float>(v), static_cast<float>(camera.fx / z_ref_m),
          static_cast<float>(camera.fy / z_ref_m)};
}

struct DepthFeature {
  float u1_m = 0, v1_m = 0;  // first probe offset (m at the reference depth): x right, y down
  float u2_m = 0, v2_m = 0;  // second probe offset
  bool operator==(const DepthFeature&) const = default;
};

// Nearest pixel of a probe, identical at training and test time (floor(x + 0.5), in float).
inline int probe_pixel(float base, float offset_m, float px_per_m) {
  return static_cast<int>(std::floor(base + offset_m * px_per_m + 0.5f));
}

// Feature response in metres. Image: DepthMatView or DepthCrop (same probe semantics).
template <class Image>
inline float probe_depth(const Image& image, float du_m, float dv_m, const FeaturePoint& p) {
  return image.at(probe_pixel(p.u, p.cos_a * du_m - p.sin_a * dv_m, p.px_per_m_u),
                  probe_pixel(p.v, p.sin_a * du_m + p.cos_a * dv_m, p.px_per_m_v));
}

template <class Image>
inline float feature_response(const Image& image, const DepthFeature& f, const FeaturePoint& p) {
  return probe_depth(image, f.u1_m, f.v1_m, p) - probe_depth(image, f.u2_m, f.v2_m, p);
}

// A candidate feature: both offsets uniform in the square [-radius_m, radius_m]^2.
inline DepthFeature random_feature(generator::Rng& rng, double radius_m) {
  DepthFeature f;
  f.u1_m = static_cast<float>(rng.uniform(-radius_m, radius_m));
  f.v1_m = static_cast<float>(rng.uniform(-radius_m, radius_m));
  f.u2_m = static_cast<float>(rng.uniform(-radius_m, radius_m));
  f.v2_m = static_cast<float>(rng.uniform(-radius_m, radius_m));
  return f;
}

}  // namespace handforge::estimator
