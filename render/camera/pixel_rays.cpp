#include "render/camera/pixel_rays.h"

namespace handforge::render {

PixelRays::PixelRays(const CameraIntrinsics& camera, int pad, const std::vector<double>& offsets)
    : n_(offsets.size()),
      x_(static_cast<size_t>(camera.width + pad) * n_),
      y_(static_cast<size_t>(camera.height + pad) * n_) {
  for (int u = 0; u < camera.width + pad; ++u)
    for (size_t a = 0; a < n_; ++a) x_[u * n_ + a] = camera.ray(u + offsets[a], 0.0).x();
  for (int v = 0; v < camera.height + pad; ++v)
    for (size_t b = 0; b < n_; ++b) y_[v * n_ + b] = camera.ray(0.0, v + offsets[b]).y();
}

}  // namespace handforge::render
