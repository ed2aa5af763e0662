#include "estimator/forest/depth_image.h"

#include <algorithm>
#include <cmath>

namespace handforge::estimator {

DepthCrop DepthCrop::from_depth(const cv::Mat1f& depth_m) {
  int u_min = depth_m.cols, u_max = -1, v_min = depth_m.rows, v_max = -1;
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* row = depth_m[v];
    for (int u = 0; u < depth_m.cols; ++u)
      if (row[u] > 0.0f) {
        u_min = std::min(u_min, u);
        u_max = std::max(u_max, u);
        v_min = std::min(v_min, v);
        v_max = std::max(v_max, v);
      }
  }
  DepthCrop c;
  if (u_max < 0) return c;
  c.u0_ = u_min;
  c.v0_ = v_min;
  c.width_ = u_max - u_min + 1;
  c.height_ = v_max - v_min + 1;
  c.mm_.resize(static_cast<size_t>(c.width_) * c.height_);
  for (int y = 0; y < c.height_; ++y)
    for (int x = 0; x < c.width_; ++x) {
      const float z = depth_m(v_min + y, u_min + x);
      c.mm_[static_cast<size_t>(y) * c.width_ + x] =
          z > 0.0f ? static_cast<uint16_t>(std::clamp(std::lround(z * 1000.0f), 1L, 65535L)) : 0;
    }
  return c;
}

}  // namespace handforge::estimator
