#include "estimator/eval/pose_overlay.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "render/hand/part_palette.h"
#include "render/image/image_io.h"

namespace handforge::estimator {
namespace {

cv::Mat3b colour_depth(const cv::Mat1f& depth_m, int scale) {
  float lo = std::numeric_limits<float>::max(), hi = 0.0f;
  for (int v = 0; v < depth_m.rows; ++v)
    for (int u = 0; u < depth_m.cols; ++u)
      if (const float d = depth_m(v, u); d > 0.0f) {
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
  cv::Mat1b grey(depth_m.size(), uint8_t{0});
  if (hi > 0.0f) {
    const float range = std::max(hi - lo, 1e-3f);
    for (int v = 0; v < depth_m.rows; ++v)
      for (int u = 0; u < depth_m.cols; ++u)
        if (const float d = depth_m(v, u); d > 0.0f)
          grey(v, u) = static_cast<uint8_t>(255.0f - 200.0f * (d - lo) / range);  // near = bright = warm
  }
  cv::Mat bgr;
  cv::applyColorMap(grey, bgr, cv::COLORMAP_INFERNO);
  for (int v = 0; v < depth_m.rows; ++v)
    for (int u = 0; u < depth_m.cols; ++u)
      if (!(depth_m(v, u) > 0.0f)) bgr.at<cv::Vec3b>(v, u) = {0, 0, 0};
  cv::Mat3b rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  if (scale > 1) cv::resize(rgb, rgb, {}, scale, scale, cv::INTER_NEAREST);
  return rgb;
}

// Pixel of a joint in the magnified picture (pixel centres at integers, OpenCV's convention).
std::optional<cv::Point> to_pixel(const render::CameraIntrinsics& camera, const Eigen::Vector3d& p, int scale) {
  if (!(p.z() > 0.0) || !p.allFinite()) return std::nullopt;
  const Eigen::Vector2d uv = camera.project(p);
  const double x = (uv.x() + 0.5) * scale - 0.5, y = (uv.y() + 0.5) * scale - 0.5;
  if (std::abs(x) > 1e5 || std::abs(y) > 1e5) return std::nullopt;
  return cv::Point(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)));
}

void draw_skeleton(cv::Mat3b& image, const render::CameraIntrinsics& camera, const Joints21& joints, int scale,
                   bool truth) {
  std::array<std::optional<cv::Point>, render::kJointCount> px;
  for (int j = 0; j < render::kJointCount; ++j) px[j] = to_pixel(camera, joints[j], scale);
  const int width = truth ? 1 : std::max(2, scale);
  for (int j = 1; j < render::kJointCount; ++j) {
    const int parent = render::joint_parent(j);
    if (!px[j] || !px[parent]) continue;
    const render::Rgb8 c = render::kPartPalette[render::bone_part(render::joint_bone(parent))];
    const cv::Scalar colour = truth ? cv::Scalar(255, 255, 255) : cv::Scalar(c.r, c.g, c.b);
    cv::line(image, *px[parent], *px[j], colour, width, cv::LINE_AA);
  }
  for (int j = 0; j < render::kJointCount; ++j)
    if (px[j]) cv::circle(image, *px[j], truth ? 2 : std::max(2, scale + 1), truth ? cv::Scalar(255, 255, 255) : cv::Scalar(255, 255, 0),
                          cv::FILLED, cv::LINE_AA);
}

// Box around the hand pixels and the joints to draw, 16 px of margin, inside the image.
cv::Rect hand_box(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera, const JointEstimate& estimate,
                  const std::optional<Joints21>& truth) {
  int x0 = depth_m.cols, y0 = depth_m.rows, x1 = -1, y1 = -1;
  const auto include = [&](double u, double v) {
    x0 = std::min(x0, static_cast<int>(std::floor(u)));
    y0 = std::min(y0, static_cast<int>(std::floor(v)));
    x1 = std::max(x1, static_cast<int>(std::ceil(u)));
    y1 = std::max(y1, static_cast<int>(std::ceil(v)));
  };
  for (int v = 0; v < depth_m.rows; ++v)
    for (int u = 0; u < depth_m.cols; ++u)
      if (depth_m(v, u) > 0.0f) include(u, v);
  const auto joints = [&](const Joints21& j) {
    for (const auto& p : j)
      if (p.z() > 0.0 && p.allFinite()) {
        const Eigen::Vector2d uv = camera.project(p);
        if (std::abs(uv.x()) < 1e5 && std::abs(uv.y()) < 1e5) include(uv.x(), uv.y());
      }
  };
  if (estimate.found) joints(estimate.xyz_m);
  if (truth) joints(*truth);
  const cv::Rect image(0, 0, depth_m.cols, depth_m.rows);
  if (x1 < 0) return image;
  return cv::Rect(cv::Point(x0 - 16, y0 - 16), cv::Point(x1 + 17, y1 + 17)) & image;
}

}  // namespace

cv::Mat3b make_pose_overlay(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                            const JointEstimate& estimate, const std::optional<Joints21>& truth, int scale,
                            bool crop) {
  if (scale < 1 || scale > 8) throw Error("overlay scale " + std::to_string(scale) + ", expected 1..8");
  if (depth_m.cols != camera.width || depth_m.rows != camera.height)
    throw Error("overlay: depth of " + std::to_string(depth_m.cols) + "x" + std::to_string(depth_m.rows) +
                " pixels, camera of " + std::to_string(camera.width) + "x" + std::to_string(camera.height));
  const cv::Rect box = crop ? hand_box(depth_m, camera, estimate, truth) : cv::Rect(0, 0, depth_m.cols, depth_m.rows);
  render::CameraIntrinsics view = camera;  // the crop's own pixel coordinates
  view.width = box.width;
  view.height = box.height;
  view.cx -= box.x;
  view.cy -= box.y;
  cv::Mat3b image = colour_depth(depth_m(box), scale);
  if (truth) draw_skeleton(image, view, *truth, scale, true);
  if (estimate.found) draw_skeleton(image, view, estimate.xyz_m, scale, false);
  return image;
}

void write_pose_overlay(const std::string& path, const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                        const JointEstimate& estimate, const std::optional<Joints21>& truth, int scale,
                        bool crop) {
  render::write_rgb_png(path, make_pose_overlay(depth_m, camera, estimate, truth, scale, crop));
}

}  // namespace handforge::estimator
