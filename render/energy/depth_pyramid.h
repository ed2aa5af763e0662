#pragma once
// The observed frame at a lower resolution for cheaper golden-energy evaluations (the annotator's
// PSO, annotator/fit/pose_fitter.h; HSO's ranking, estimator/hsf):
// a camera `factor` times smaller whose pixel (i, j) looks along exactly the ray of the original
// pixel (f i, f j), and the observed depth sampled at those pixels. Sampling the same rays (rather
// than averaging blocks) keeps eq. 7.2 exact at the right pose: a rendered hypothesis and the
// observation agree pixel for pixel, with no blended edges charged tau.
#include <opencv2/core.hpp>

#include "render/camera/camera.h"

namespace handforge::render {

// Width and height ceil(W / factor), ceil(H / factor); focal lengths and principal point divided by
// `factor` (u' = u / factor). factor 1 returns the camera.
CameraIntrinsics downscale_camera(const CameraIntrinsics& camera, int factor);

// out(j, i) = depth(factor j, factor i). depth: H x W, m, 0 = missing.
cv::Mat1f downscale_depth(const cv::Mat1f& depth, int factor);

}  // namespace handforge::render
