#pragma once
// Time-of-flight sensor noise, Kinect v2 / Senz3D class (docs/design.md §5; the explicitly modelled
// flying pixels of MSHD, thesis §4.2.2 / §5.2, Sharp et al. 2015; Lefloch et al. 2013;
// Sarbolandi et al. 2015). Stages, in order (docs/noise.md has the formulas and sources):
//   1. flying pixels: on depth edges, the returns of supersample x supersample sub-pixel rays are
//      mixed (1 / t^2 weighted mean of the hits); too few returns -> missing; none with
//      supersample 1;
//   2. grazing-angle dropout from the normals;
//   3. axial Gaussian noise sigma(z) = base + lin * z + quad * z^2;
//   4. working range.
// All images are camera.height x camera.width; depth in m, 0 = missing.
#include <opencv2/core.hpp>

#include "render/camera/camera.h"
#include "render/noise/frame_rng.h"
#include "render/noise/noise_model.h"
#include "render/raycast/scene_query.h"

namespace handforge::render {

// Axial standard deviation at depth z (m).
double tof_sigma(const TofParams& params, double z);

// Depth with every edge pixel (depth_edge_mask) replaced by the mix of its sub-pixel returns: sub-ray
// (a, b) of pixel (x, y) goes through (x + (a + 0.5) / S - 0.5, y + (b + 0.5) / S - 0.5) from the
// camera centre with z = 1, so its hit distance is depth. For odd S the centre sub-ray is the pixel's
// own ray and takes `depth`. Unless params.cast_all_subrays, a sub-ray is cast (one batched scene
// query) only if one of the (up to three) neighbours on its side of the pixel -- (sx, 0), (0, sy),
// (sx, sy) for its offset signs -- is across an edge (depths_differ) or outside the image; otherwise
// its hit is interpolated from the 1 / z of the pixel and those neighbours, which equals the cast on
// any plane (docs/noise.md). On a hand at 0.25-0.5 m that casts ~40 % of the sub-rays.
cv::Mat1f tof_flying_pixels(const TofParams& params, const CameraIntrinsics& camera,
                            const cv::Mat1f& depth, const SceneQuery& scene);

// 255 where the angle between the surface normal and the viewing ray exceeds grazing_dropout_deg.
// Zero or non-finite normals are never dropped. apply_time_of_flight makes the same per-pixel test
// inline, on valid pixels only (no mask image); this is its whole-image form, for inspection and tests.
cv::Mat1b grazing_mask(const TofParams& params, const CameraIntrinsics& camera,
                       const cv::Mat3f& normals);

// The whole model on a sanitized clean depth (see apply_noise.h for the arguments): normals the same
// size as depth, scene non-null when supersample > 1 (NoiseModel::needs; apply_noise checks both).
cv::Mat1f apply_time_of_flight(const TofParams& params, const CameraIntrinsics& camera,
                               const cv::Mat1f& depth, const cv::Mat3f& normals,
                               const SceneQuery* scene, const FrameRng& rng);

}  // namespace handforge::render
