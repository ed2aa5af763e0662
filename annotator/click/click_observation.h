#pragma once
// What a frame's clicks say about the hand (docs/design.md §7 step 2, thesis §4.1.1): a visible click
// becomes a 3D joint -- the robust depth under the click (click_depth.h) plus the joint's flesh
// radius, since the sensor sees the skin in front of the joint's centre, unprojected with the
// dataset camera; an occluded click stays a 2D pixel position. A visible click with no depth under
// it cannot become 3D: it is reported (a warning naming file:line and joint) and treated as occluded.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "annotator/click/click_depth.h"
#include "annotator/click/click_file.h"
#include "render/camera/camera.h"
#include "render/hand/skeleton.h"

namespace handforge::annotator {

enum class JointClick {
  kNone,      // not clicked
  kVisible,   // 3D: xyz and uv
  kOccluded,  // 2D: uv only
};

struct JointObservation {
  JointClick kind = JointClick::kNone;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();   // px (the click)
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  // m, camera frame (kVisible only)
  double surface_depth_m = 0.0;                   // the depth read under the click (kVisible only)
};

struct ClickObservations {
  std::array<JointObservation, render::kJointCount> joints{};
  std::vector<std::string> warnings;  // one line each: visible clicks on missing depth

  int count(JointClick kind) const;
  // Bit j set when joint j is kVisible: the joint subset of the pose database query.
  uint32_t visible_mask() const;
  uint32_t occluded_mask() const;
};

struct ClickObservationOptions {
  ClickDepthOptions depth;
  // Depth added behind the surface read under a visible click (m, per joint), so the 3D point is the
  // joint's centre, not its skin: the flesh radii of the reference hand (RestSkeleton::radius of
  // the default shape) by default. Zeros give the thesis' raw "Z-value of that 2D position".
  std::array<double, render::kJointCount> centre_offset_m = reference_joint_radii();
  // Throws Error naming the field: radius_px in 0..20, surface_band_m > 0, offsets in [0, 0.05] m.
  void validate() const;

  static std::array<double, render::kJointCount> reference_joint_radii();
};

// depth_m: H x W, m, 0 = missing (the frame's depth, as the person saw it); camera: the dataset's.
// Throws Error "<clicks.where>: <joint> (u, v) = (400.0, 12.0): outside the 320x240 image" for a
// click outside [-0.5, W - 0.5) x [-0.5, H - 0.5), and for a depth image of another size.
// The bounds check of observe_clicks alone (no depth needed), to refuse a bad clicks file before
// any frame is fitted.
void check_clicks_inside(const FrameClicks& clicks, const render::CameraIntrinsics& camera);

ClickObservations observe_clicks(const FrameClicks& clicks, const cv::Mat1f& depth_m,
                                 const render::CameraIntrinsics& camera,
                                 const ClickObservationOptions& options = {});

}  // namespace handforge::annotator
