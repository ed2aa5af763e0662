#pragma once
// Structured-light sensor noise, Kinect v1 / Primesense class (docs/design.md §5; thesis §5.2 "Sensor
// noise": boundary shadows and the loss of structures thinner than the dot pattern, Fig. 5.1).
// Stages, in order (docs/noise.md has the formulas and sources):
//   1. emitter shadows: pixels the emitter (at +baseline along x) cannot see are missing;
//   2. thin-structure dropout: connected structures in which no disc of diameter dot_spacing_px
//      fits (fingertips far away) are lost with thin_dropout_probability;
//   3. lateral edge jitter: pixels on depth edges take the value of a neighbour displaced by
//      N(0, lateral_jitter_px^2) per axis (rounded to the pixel grid);
//   4. axial noise and disparity quantisation: Gaussian in disparity, then rounding to the step;
//   5. working range.
// All images are camera.height x camera.width; depth in m, 0 = missing.
#include <opencv2/core.hpp>

#include "render/camera/camera.h"
#include "render/noise/frame_rng.h"
#include "render/noise/noise_model.h"
#include "render/raycast/scene_query.h"

namespace handforge::render {

// Total axial standard deviation at depth z (m): base + quad * (z - z0)^2 (Nguyen et al. 2012).
double structured_light_sigma(const StructuredLightParams& params, double z);

// Depth step (m) between adjacent disparity levels at depth z: z^2 * step / (f * b).
double structured_light_depth_step(const StructuredLightParams& params, double z);

// z (m) -> f*b / (round(f*b/z / step) * step); 0 when the rounded disparity is 0. No noise.
double quantise_structured_light_depth(const StructuredLightParams& params, double z);

// 255 where the emitter cannot see the pixel's surface point: a ray from the point towards the
// emitter at (baseline_m, 0, 0) hits the scene. Valid pixels only; one batched scene query.
cv::Mat1b emitter_shadow_mask(const StructuredLightParams& params, const CameraIntrinsics& camera,
                              const cv::Mat1f& depth, const SceneQuery& scene);

// 255 on valid pixels that belong to a structure thinner than dot_spacing_px: a morphological
// opening with a disc of that diameter, where a pixel's disc is blocked by missing pixels or by
// pixels more than edge_jump_m behind it (occluding edges; nearer occluders do not thin a surface).
cv::Mat1b thin_structure_mask(const StructuredLightParams& params, const cv::Mat1f& depth);

// The whole model on a sanitized clean depth (see apply_noise.h for the arguments).
cv::Mat1f apply_structured_light(const StructuredLightParams& params, const CameraIntrinsics& camera,
                                 const cv::Mat1f& depth, const SceneQuery& scene, const FrameRng& rng);

}  // namespace handforge::render
