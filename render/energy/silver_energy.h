#pragma once
// The silver energy (thesis eq. 7.4-7.6): a rendering-free score of the child positions y_l of a
// partial pose, summed over the positions x:
//   E(y_l) = sum_x [B(x) + D(x)],                                                    (7.4)
//   B(x)   = min(|p(x) - z|, t0) / t0 over the silhouette's pixels z,                (7.5)
//            the 2-D distance transform of the observed silhouette at the projection p(x),
//            truncated at t0 = 10 px and normalised to [0, 1] (0 inside);
//   D(x)   = 0 when B(x) > 0, else the depth "safe zone" term                         (7.6)
//            min(1, (I(x) - x_z - t1) / a)   when the joint is more than t1 in front of the surface,
//            min(1, (x_z - I(x) - t2) / a)   when it is more than t2 behind it, 0 in between.
// The thesis prints max(1, .) in eq. 7.6; with it every joint outside the zone would cost at least
// 1, a step at the border. Its text asks for "a soft penalty around the safe zone border" and for
// terms normalised like B, so we read it as the ramp min(1, .), 0 at the border and 1 an a beyond.
// t1 = 15 mm for the wrist and 5 mm for the other joints, t2 = 250 mm (a hand's length, for
// self-occluded joints), a = 10 mm (thesis §7.5.2).
#include <Eigen/Core>
#include <span>

#include <opencv2/core.hpp>

#include "render/camera/camera.h"
#include "render/hand/skeleton.h"

namespace handforge::render {

struct SilverEnergyOptions {
  double truncation_px = 10.0;   // t0
  double front_wrist_m = 0.015;  // t1 for the wrist
  double front_joint_m = 0.005;  // t1 for every other joint
  double behind_m = 0.25;        // t2
  double softness_m = 0.01;      // a
  void validate() const;         // throws Error naming the field
  double front_m(int joint) const { return joint == kWrist ? front_wrist_m : front_joint_m; }  // t1 of a joint
};

class SilverEnergy {
 public:
  // depth: the segmented observation, H x W, m, 0 = background (every pixel > 0 is hand); must
  // have the camera's size. The distance transform is computed once, here, in the silhouette's box
  // grown by t0 (outside it B = 1 anyway).
  SilverEnergy(const cv::Mat1f& depth, const CameraIntrinsics& camera, SilverEnergyOptions options = {});

  double silhouette_term(const Eigen::Vector3d& x) const;                  // B(x), eq. 7.5
  double depth_term(const Eigen::Vector3d& x, double front_m) const;       // D(x), eq. 7.6, t1 = front_m
  // Eq. 7.4 over `points` (camera frame, m), all with the tolerance t1 = front_m.
  double energy(std::span<const Eigen::Vector3d> points, double front_m) const;
  const SilverEnergyOptions& options() const { return options_; }

 private:
  // Pixel of x, or false when x is behind the camera or projects outside the image.
  bool pixel(const Eigen::Vector3d& x, int& u, int& v) const;

  cv::Mat1f depth_;
  CameraIntrinsics camera_;
  SilverEnergyOptions options_;
  cv::Rect box_;         // where the distance transform was computed (image coordinates)
  cv::Mat1f distance_;   // px to the nearest silhouette pixel, inside box_
};

}  // namespace handforge::render
