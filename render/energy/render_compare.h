#pragma once
// Render-and-compare: the golden energy (eq. 7.2) of one pose hypothesis against an observed frame,
// drawing only the hypothesis' projected box at the observed camera. This is the call PSO
// fitting and HSO make thousands of times per frame.
#include <optional>

#include "render/camera/camera.h"
#include "render/energy/golden_energy.h"
#include "render/raycast/hand_renderer.h"

namespace handforge::render {

struct HypothesisEnergy {
  double energy = 0.0;  // m, eq. 7.2
  cv::Rect region;      // bounding rectangle of the pixels drawn (no return outside it)
  int cast_pixels = 0;  // pixel centres tested (rays cast, or centres the rasterizer tested)
};

// `observed` must have the camera's image size. The hypothesis is rasterized (HandRenderOptions::
// rasterize: the camera rays' image up to rounding, without refitting the BVH); `rasterize` false
// ray casts it, for comparison.
HypothesisEnergy hypothesis_energy(HandRenderer& renderer, const ObservedDepth& observed,
                                   const CameraIntrinsics& camera, const HandPose& pose,
                                   const std::optional<HandShape>& shape, bool rasterize = true,
                                   double tau = kGoldenTau);

}  // namespace handforge::render
