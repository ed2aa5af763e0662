#include "render/camera/pixel_rays.h"

namespace handforge::render {

PixelRays::PixelRays(const CameraIntrinsics& camera, int pad)
    : x(static_cast<size_t>(camera.width + pad)), y(static_cast<size_t>(camera.height + pad)) {
  for (size_t u = 0; u < x.size(); ++u) x[u] = static_cast<float>(camera.ray(static_cast<double>(u), 0.0).x());
  for (size_t v = 0; v < y.size(); ++v) y[v] = static_cast<float>(camera.ray(0.0, static_cast<double>(v)).y());
}

}  // namespace handforge::render
