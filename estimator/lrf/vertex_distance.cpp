#include "estimator/lrf/vertex_distance.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/error.h"
#include "estimator/forest/depth_image.h"

namespace handforge::estimator {

namespace {

// Mean depth along the Bresenham line from (u0, v0) to (u1, v1), background as kBackgroundDepthM.
double line_mean_depth(const DepthMatView& image, int u0, int v0, int u1, int v1) {
  const int du = std::abs(u1 - u0), dv = -std::abs(v1 - v0);
  const int su = u0 < u1 ? 1 : -1, sv = v0 < v1 ? 1 : -1;
  int err = du + dv, u = u0, v = v0;
  double sum = 0;
  int count = 0;
  for (;;) {
    sum += image.at(u, v);
    ++count;
    if (u == u1 && v == v1) break;
    const int e2 = 2 * err;
    if (e2 >= dv) err += dv, u += su;
    if (e2 <= du) err += du, v += sv;
  }
  return sum / count;
}

}  // namespace

Eigen::MatrixXd frame_vertex_distances(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                                       const std::vector<Eigen::Vector3d>& xyz, VertexDistance kind) {
  const int n = static_cast<int>(xyz.size());
  Eigen::MatrixXd d(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) d(i, j) = (xyz[i] - xyz[j]).norm();
  if (kind == VertexDistance::kEuclidean) return d;
  const DepthMatView image(depth_m);
  std::vector<int> pu(n), pv(n);
  std::vector<double> surface(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p = camera.project(xyz[i]);
    pu[i] = static_cast<int>(std::floor(p.x() + 0.5));
    pv[i] = static_cast<int>(std::floor(p.y() + 0.5));
    // I(x) of §6.4.2; a vertex over background (the wrist once the forearm is cut away) uses its own
    // depth, so its edges are judged by the line alone.
    const float z = image.at(pu[i], pv[i]);
    surface[i] = z < kBackgroundDepthM ? z : xyz[i].z();
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (line_mean_depth(image, pu[i], pv[i], pu[j], pv[j]) > std::max(surface[i], surface[j])) d(i, j) = d(j, i) = inf;
  // Floyd-Warshall: n is 17-22.
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) d(i, j) = std::min(d(i, j), d(i, k) + d(k, j));
  return d;
}

VertexDistanceAverage::VertexDistanceAverage(int n)
    : sum_(Eigen::MatrixXd::Zero(n, n)), count_(Eigen::MatrixXd::Zero(n, n)), euclidean_sum_(Eigen::MatrixXd::Zero(n, n)) {}

void VertexDistanceAverage::add(const Eigen::MatrixXd& frame, const Eigen::MatrixXd& euclidean) {
  for (int i = 0; i < frame.rows(); ++i)
    for (int j = 0; j < frame.cols(); ++j)
      if (std::isfinite(frame(i, j))) sum_(i, j) += frame(i, j), count_(i, j) += 1;
  euclidean_sum_ += euclidean;
  ++frames_;
}

Eigen::MatrixXd VertexDistanceAverage::mean() const {
  if (frames_ == 0) throw Error("vertex distances: no frames");
  Eigen::MatrixXd m(sum_.rows(), sum_.cols());
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j)
      m(i, j) = count_(i, j) > 0 ? sum_(i, j) / count_(i, j) : euclidean_sum_(i, j) / static_cast<double>(frames_);
  return m;
}

}  // namespace handforge::estimator
