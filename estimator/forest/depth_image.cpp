#include "estimator/forest/depth_image.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace handforge::estimator {

DepthCrop DepthCrop::from_depth(const cv::Mat1f& depth_m) {
  if (depth_m.cols > 32767) throw Error("depth image " + std::to_string(depth_m.cols) + " px wide, a crop holds at most 32767");
  DepthCrop c;
  std::vector<Row> rows(static_cast<size_t>(depth_m.rows));
  int v_min = depth_m.rows, v_max = -1;
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* row = depth_m[v];
    int first = depth_m.cols, last = -1;
    for (int u = 0; u < depth_m.cols; ++u)
      if (row[u] > 0.0f) {
        first = std::min(first, u);
        last = u;
      }
    if (last < 0) continue;
    v_min = std::min(v_min, v);
    v_max = v;
    rows[static_cast<size_t>(v)].u0 = static_cast<int16_t>(first);
    rows[static_cast<size_t>(v)].width = static_cast<uint16_t>(last - first + 1);
  }
  if (v_max < 0) return c;
  c.v0_ = v_min;
  c.rows_.assign(rows.begin() + v_min, rows.begin() + v_max + 1);
  size_t total = 0;
  for (Row& r : c.rows_) {
    r.offset = static_cast<uint32_t>(total);
    total += r.width;
  }
  c.mm_.resize(total);
  for (size_t y = 0; y < c.rows_.size(); ++y) {
    const Row& r = c.rows_[y];
    const float* row = depth_m[v_min + static_cast<int>(y)];
    for (int x = 0; x < r.width; ++x) {
      const float z = row[r.u0 + x];
      c.mm_[r.offset + static_cast<uint32_t>(x)] =
          z > 0.0f ? static_cast<uint16_t>(std::clamp(std::lround(z * 1000.0f), 1L, 65535L)) : 0;
    }
  }
  return c;
}

}  // namespace handforge::estimator
