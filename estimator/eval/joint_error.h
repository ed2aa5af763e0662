#pragma once
// Per-frame pose error of thesis §4.3.1: the Euclidean error of every joint, their mean D_avg
// (eq. 4.2) and their maximum D_max (eq. 4.3). Millimetres throughout, because every published
// hand-pose result (ICVL, NYU, MSRA) is quoted in mm.
#include <Eigen/Core>
#include <vector>

namespace handforge::estimator {

struct FrameError {
  std::vector<double> joint_mm;  // |y_j - ŷ_j|_2 per joint, mm, in the order of the joint set
  double mean_mm = 0.0;          // eq. 4.2: D_avg = 1/|J| sum_j |y_j - ŷ_j|_2
  double max_mm = 0.0;           // eq. 4.3: D_max = max_j |y_j - ŷ_j|_2
};

// predicted, truth: the same joints in the same order and unit; `to_mm` scales that unit to mm
// (1000 for metres, 1 for millimetres). Throws Error when the sizes differ or are zero, or a
// coordinate is not finite.
FrameError frame_error(const std::vector<Eigen::Vector3d>& predicted,
                       const std::vector<Eigen::Vector3d>& truth, double to_mm);

}  // namespace handforge::estimator
