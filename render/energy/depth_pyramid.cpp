#include "render/energy/depth_pyramid.h"

#include "core/error.h"

namespace handforge::render {

CameraIntrinsics downscale_camera(const CameraIntrinsics& camera, int factor) {
  if (factor < 1) throw Error("downscale factor " + std::to_string(factor) + ": expected >= 1");
  if (factor == 1) return camera;
  CameraIntrinsics c = camera;
  c.width = (camera.width + factor - 1) / factor;
  c.height = (camera.height + factor - 1) / factor;
  c.fx = camera.fx / factor;
  c.fy = camera.fy / factor;
  c.cx = camera.cx / factor;
  c.cy = camera.cy / factor;
  return c;
}

cv::Mat1f downscale_depth(const cv::Mat1f& depth, int factor) {
  if (factor < 1) throw Error("downscale factor " + std::to_string(factor) + ": expected >= 1");
  if (factor == 1) return depth.clone();
  const int w = (depth.cols + factor - 1) / factor, h = (depth.rows + factor - 1) / factor;
  cv::Mat1f out(h, w);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) out(j, i) = depth(j * factor, i * factor);
  return out;
}

}  // namespace handforge::render
