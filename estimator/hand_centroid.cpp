#include "estimator/hand_centroid.h"

namespace handforge::estimator {

std::optional<HandCentroid> hand_centroid(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* row = depth_m[v];
    for (int u = 0; u < depth_m.cols; ++u)
      if (row[u] > 0.0f) {
        sum += camera.unproject(u, v, row[u]);
        ++n;
      }
  }
  if (n == 0) return std::nullopt;
  HandCentroid c;
  c.xyz_m = sum / n;
  const Eigen::Vector2d uv = camera.project(c.xyz_m);
  c.u = uv.x();
  c.v = uv.y();
  c.pixels = n;
  return c;
}

}  // namespace handforge::estimator
