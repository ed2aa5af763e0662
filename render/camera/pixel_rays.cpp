#include "render/camera/pixel_rays.h"

#include <cmath>

#include "core/error.h"
#include "core/number_text.h"

namespace handforge::render {

namespace {

void check_slope(double slope, const char* field, double focal) {
  if (!(std::abs(slope) <= kMaxRaySlope))
    throw Error(std::string("camera.") + field + ": " + number_text(focal) + " gives a ray direction of " +
                number_text(slope) + ", expected |x|, |y| <= " + number_text(kMaxRaySlope) + " (a larger focal length)");
}

}  // namespace

PixelRays::PixelRays(const CameraIntrinsics& camera, int pad, const std::vector<double>& offsets)
    : n_(offsets.size()),
      x_(static_cast<size_t>(camera.width + pad) * n_),
      y_(static_cast<size_t>(camera.height + pad) * n_) {
  for (int u = 0; u < camera.width + pad; ++u)
    for (size_t a = 0; a < n_; ++a) check_slope(x_[u * n_ + a] = camera.ray(u + offsets[a], 0.0).x(), "fx", camera.fx);
  for (int v = 0; v < camera.height + pad; ++v)
    for (size_t b = 0; b < n_; ++b) check_slope(y_[v * n_ + b] = camera.ray(0.0, v + offsets[b]).y(), "fy", camera.fy);
}

}  // namespace handforge::render
