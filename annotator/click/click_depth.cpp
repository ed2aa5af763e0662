#include "annotator/click/click_depth.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace handforge::annotator {

std::optional<double> click_depth(const cv::Mat1f& depth_m, double u, double v, const ClickDepthOptions& options) {
  if (!(std::isfinite(u) && std::isfinite(v))) return std::nullopt;
  const int cu = static_cast<int>(std::lround(u)), cv_ = static_cast<int>(std::lround(v));
  if (cu < 0 || cv_ < 0 || cu >= depth_m.cols || cv_ >= depth_m.rows) return std::nullopt;
  std::vector<float> valid;
  const int r = std::max(0, options.radius_px);
  for (int y = std::max(0, cv_ - r); y <= std::min(depth_m.rows - 1, cv_ + r); ++y)
    for (int x = std::max(0, cu - r); x <= std::min(depth_m.cols - 1, cu + r); ++x)
      if (depth_m(y, x) > 0.0f && std::isfinite(depth_m(y, x))) valid.push_back(depth_m(y, x));
  if (valid.empty()) return std::nullopt;
  const float nearest = *std::min_element(valid.begin(), valid.end());
  const float centre = depth_m(cv_, cu);
  float front = nearest;  // the near edge of the surface to read
  if (centre > 0.0f && std::isfinite(centre) && centre - nearest <= options.background_jump_m) {
    // The clicked pixel's own surface: its nearest depth within the band in front of the centre.
    front = centre;
    for (float z : valid)
      if (z < front && z >= centre - options.surface_band_m) front = z;
  }
  std::erase_if(valid, [&](float z) { return z < front || z > front + options.surface_band_m; });
  // Lower median: always one of the measured depths.
  std::nth_element(valid.begin(), valid.begin() + (valid.size() - 1) / 2, valid.end());
  return valid[(valid.size() - 1) / 2];
}

}  // namespace handforge::annotator
