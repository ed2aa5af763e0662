#pragma once
// A finger-level golden energy for ranking a finger node's samples (layers 3 and 4 of
// kinematic_nodes.h), where the silver energy (eq. 7.4-7.6) cannot tell a curled finger from a
// straight one inside the silhouette (docs/reproduction/hso.md, "A finger-level golden term").
//
// Eq. 7.2 compares the rendered hand R with the observation I over both silhouettes:
// sum_u min(|I(u) - R(u)|, tau). Between two samples of one finger, with the rest of the hand fixed,
// only the pixels the finger covers change; if the rest of the hand does not cover them, such a
// pixel costs min(|I - R_finger|, tau) with the finger and [I > 0] tau without it. So a sample is
// ranked by
//   E_f = sum over pixels u the finger covers of (min(|I(u) - R_f(u)|, tau) - [I(u) > 0] tau) / tau,
// each pixel in [-1, 1]: covering observed hand at its depth earns -1, covering background costs +1.
// Unlike the silver energy it rewards explaining the observed pixels, not only lying inside them.
// The finger is drawn without the mesh renderer: each bone is a sphere-swept segment (capsule) of
// the joints' flesh radius, rasterised on the coarse pixel grid of render/energy/depth_pyramid.h,
// each pixel seeing the nearest bone surface along the projected segment.
#include <span>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "render/camera/camera.h"
#include "render/energy/golden_energy.h"

namespace handforge::estimator {

struct CapsuleBone {
  Eigen::Vector3d from, to;  // joint centres, camera frame, m
  double radius = 0;         // m
};

class FingerGoldenEnergy {
 public:
  // depth: the observation on `camera`'s pixel grid (m, 0 = no hand), e.g. downscale_depth's.
  FingerGoldenEnergy(const cv::Mat1f& depth, const render::CameraIntrinsics& camera, double tau = render::kGoldenTau);

  // E_f of the bones (above); 0 when they cover no pixel or lie behind the camera.
  double energy(std::span<const CapsuleBone> bones) const;

 private:
  cv::Mat1f depth_;
  render::CameraIntrinsics camera_;
  double tau_;
};

}  // namespace handforge::estimator
