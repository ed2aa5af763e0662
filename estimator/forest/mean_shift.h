#pragma once
// Weighted mean shift with a Gaussian kernel (Cheng 1995) in 3-D: the mode seeking that replaces
// the exhaustive search of the Parzen density of thesis eq. 3.5,
//     L_j(y') = sum_{y in Y_j} w_y / (n b_j) exp(-|| (y' - y) / b_j ||^2),
// (Girshick et al. 2011): from each seed, y <- sum w K(y - y_i) y_i / sum w K(y - y_i) until it moves
// less than a tolerance; converged points closer than half a bandwidth are one mode. Used to
// cluster the offsets at a leaf (training) and to aggregate the votes of all pixels and trees
// (test time).
#include <Eigen/Core>
#include <vector>

namespace handforge::estimator {

struct WeightedPoint {
  Eigen::Vector3f xyz;  // m
  float weight = 1;     // >= 0
};

struct Mode {
  Eigen::Vector3f xyz;  // m
  float density = 0;    // sum_i w_i exp(-|y - y_i|^2 / b^2) at the mode (unnormalised)
  float support = 0;    // weight of the points within one bandwidth of the mode / total weight
};

struct MeanShiftOptions {
  float bandwidth_m = 0.02f;  // b of eq. 3.5
  int max_seeds = 16;         // seeds spread over the points by weight rank (all points when fewer)
  int max_iterations = 20;
  float tolerance_m = 1e-4f;  // stop when a step is shorter
  int max_modes = 2;          // keep the densest modes ("the first 1 or 2 modes", thesis §3.4)
};

// One climb from `seed`: the mode whose basin holds the seed; *density (optional) is the kernel sum
// at the last step, 0 when no point is within reach (the seed is returned then).
Eigen::Vector3f mean_shift_climb(const std::vector<WeightedPoint>& points, Eigen::Vector3f seed,
                                 const MeanShiftOptions& options, float* density = nullptr);

// Modes sorted by density (densest first), at most options.max_modes; empty when `points` is
// empty or weighs nothing. Deterministic: seeds are taken by weight rank, ties by index.
std::vector<Mode> mean_shift_modes(const std::vector<WeightedPoint>& points, const MeanShiftOptions& options);

}  // namespace handforge::estimator
