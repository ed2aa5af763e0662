#pragma once
// A picture of one estimate for people: the depth frame colour-mapped (near = warm, missing =
// black) with the estimated 21-joint skeleton drawn over it, bones in the part colours of
// render/hand/part_palette.h; optionally the ground truth as a thin white skeleton underneath.
// Used by the live runner's --out overlays and the evaluation report's example frames.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "estimator/estimator.h"
#include "render/camera/camera.h"

namespace handforge::estimator {

using Joints21 = std::array<Eigen::Vector3d, render::kJointCount>;

// depth_m: H x W, m, 0 = missing; camera: its intrinsics; estimate: drawn when found; truth:
// camera-frame joints (m). scale: integer magnification (1..8) so small frames stay readable.
// crop: show only the box around the hand pixels and the drawn joints (plus a margin).
// Returns (scale h) x (scale w) RGB (R, G, B channel order), h x w the frame's or the crop's size.
cv::Mat3b make_pose_overlay(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                            const JointEstimate& estimate, const std::optional<Joints21>& truth = std::nullopt,
                            int scale = 2, bool crop = false);

// make_pose_overlay written as an RGB PNG (atomic).
void write_pose_overlay(const std::string& path, const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                        const JointEstimate& estimate, const std::optional<Joints21>& truth = std::nullopt,
                        int scale = 2, bool crop = false);

}  // namespace handforge::estimator
