#pragma once
// Centroid of a segmented hand frame: the 3D mean of the back-projected foreground pixels. It is
// the reference point of the holistic baseline's offsets (thesis §6.3.1) and of the
// centroid-normalised features (eq. 6.3).
#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "render/camera/camera.h"

namespace handforge::estimator {

struct HandCentroid {
  Eigen::Vector3d xyz_m;  // camera frame, m
  double u = 0.0, v = 0.0;  // its pixel
  int pixels = 0;           // foreground pixels averaged
};

// depth_m: H x W, m, 0 = missing; every pixel with depth > 0 is foreground (the frame is segmented).
// nullopt when the frame has no foreground pixel.
std::optional<HandCentroid> hand_centroid(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera);

}  // namespace handforge::estimator
