#pragma once
// A frame an evaluation keeps for the report's pictures: what the estimator saw, what it said and
// the ground truth.
#include <Eigen/Core>
#include <array>
#include <string>

#include <opencv2/core.hpp>

#include "estimator/estimator.h"
#include "render/hand/joint_positions.h"

namespace handforge::estimator {

struct ExampleFrame {
  std::string what;          // "first frame", "largest error"
  std::string id;            // frame id
  double max_error_mm = 0;   // D_max of the frame (NaN: no estimate)
  cv::Mat1f depth_m;         // H x W, m: the depth the estimator saw (segmented)
  JointEstimate estimate;
  std::array<Eigen::Vector3d, render::kJointCount> truth_xyz_m = render::zero_joints();  // camera frame, m
};

}  // namespace handforge::estimator
