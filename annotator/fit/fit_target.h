#pragma once
// What one frame offers a fit (docs/design.md §7 steps 2 and 5): the observed depth of the hand, the
// camera, and per joint an optional 3D position (a visible click: depth read under it) or an
// optional 2D pixel (an occluded click), plus an optional previous pose for the temporal term.
#include <Eigen/Core>
#include <array>
#include <optional>

#include <opencv2/core.hpp>

#include "render/camera/camera.h"
#include "render/hand/pose.h"
#include "render/hand/skeleton.h"

namespace handforge::annotator {

struct FitTarget {
  // H x W (the camera's size), m, 0 = missing: the segmented hand; everything that is not hand
  // should be 0, since the golden energy charges tau for observed pixels the model does not cover.
  cv::Mat1f depth;
  render::CameraIntrinsics camera;
  // Visible joints: the 3D joint centre, m, camera frame.
  std::array<std::optional<Eigen::Vector3d>, render::kJointCount> joints_xyz{};
  // Occluded joints: the clicked pixel (u, v), px, at the camera's resolution. A joint with a 3D
  // position should not also have a 2D one (the 3D term already covers it).
  std::array<std::optional<Eigen::Vector2d>, render::kJointCount> joints_uv{};
  // The previous frame's fit (tracking): the temporal term pulls joints towards its joints.
  std::optional<render::HandPose> previous;

  int visible_count() const;
  int occluded_count() const;
};

}  // namespace handforge::annotator
