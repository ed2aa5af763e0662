#pragma once
// Distances between the LTM's observable vertices (the centroid and the parts), averaged over the
// training set (thesis eq. 6.2): d_xy = sum_I delta(I, x, y) / |D|, with delta either
//   Euclidean — |x - y| in 3-D; or
//   geodesic  — §6.4.2: the fully connected graph of the vertices with Euclidean edge lengths,
//               minus every edge whose projected 2-D Bresenham line on the depth image averages a
//               depth larger than max(I(x), I(y)) (the line leaves the hand: a depth discontinuity),
//               then shortest paths in what remains.
// A pair with no path left in a frame (the graph fell apart) is averaged over the frames where it
// has one; a pair never connected keeps its mean Euclidean distance.
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "render/camera/camera.h"

namespace handforge::estimator {

enum class VertexDistance { kEuclidean, kGeodesic };

// One frame's delta(I, x, y) for all pairs; infinity where no path exists. depth_m: the segmented
// hand (0 = background, which reads as far away); xyz: the vertices, m, camera frame.
Eigen::MatrixXd frame_vertex_distances(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                                       const std::vector<Eigen::Vector3d>& xyz, VertexDistance kind);

// Running mean of eq. 6.2 over frames (add() from one thread at a time).
class VertexDistanceAverage {
 public:
  explicit VertexDistanceAverage(int vertices);
  void add(const Eigen::MatrixXd& frame, const Eigen::MatrixXd& euclidean);
  Eigen::MatrixXd mean() const;
  size_t frames() const { return frames_; }

 private:
  Eigen::MatrixXd sum_, count_, euclidean_sum_;
  size_t frames_ = 0;
};

}  // namespace handforge::estimator
