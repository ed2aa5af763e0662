#include "estimator/training/inplane_rotation.h"

#include <cmath>
#include <numbers>

#include "generator/sampling/random.h"

namespace handforge::estimator {

namespace {

constexpr uint64_t kAngleStream = 10;

// out(v, u) = in(source of (u, v)), the source found by rotating the pixel's ray back by -angle.
template <class Pixel>
cv::Mat_<Pixel> rotate_image(const cv::Mat_<Pixel>& in, double c, double s, const render::CameraIntrinsics& k) {
  cv::Mat_<Pixel> out(in.size(), Pixel{0});
  for (int v = 0; v < in.rows; ++v)
    for (int u = 0; u < in.cols; ++u) {
      const double x = (u - k.cx) / k.fx, y = (v - k.cy) / k.fy;
      const long us = std::lround(k.cx + k.fx * (c * x + s * y));
      const long vs = std::lround(k.cy + k.fy * (-s * x + c * y));
      if (us >= 0 && vs >= 0 && us < in.cols && vs < in.rows) out(v, u) = in(static_cast<int>(vs), static_cast<int>(us));
    }
  return out;
}

}  // namespace

double inplane_angle_deg(const InplaneAugmentation& augment, uint64_t frame_index, uint64_t copy) {
  generator::Rng rng(generator::stream_seed(augment.seed, frame_index, kAngleStream, copy));
  return rng.uniform(-augment.max_deg, augment.max_deg);
}

void rotate_inplane(LoadedFrame& f, double angle_deg, const render::CameraIntrinsics& camera) {
  const double a = angle_deg * std::numbers::pi / 180.0, c = std::cos(a), s = std::sin(a);
  f.depth_m = rotate_image(f.depth_m, c, s, camera);
  f.labels = rotate_image(f.labels, c, s, camera);
  for (Eigen::Vector3d& j : f.joints) j = Eigen::Vector3d(c * j.x() - s * j.y(), s * j.x() + c * j.y(), j.z());
}

}  // namespace handforge::estimator
