#include "render/image/preview.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "render/hand/part_palette.h"
#include "render/image/image_io.h"

namespace handforge::render {

namespace {

// Depth normalised over its valid pixels: near -> 1, far -> 0, so that the hand in front stands out.
cv::Mat1b depth_to_byte(const cv::Mat1f& depth, cv::Mat1b& valid) {
  valid = depth > 0.0f;
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(depth, &lo, &hi, nullptr, nullptr, valid);
  cv::Mat1b out = cv::Mat1b::zeros(depth.size());
  if (cv::countNonZero(valid) == 0) return out;
  const double span = std::max(hi - lo, 1e-6);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u)
      if (valid(v, u))
        out(v, u) = cv::saturate_cast<uint8_t>(40.0 + 215.0 * (hi - depth(v, u)) / span);
  return out;
}

cv::Vec3b palette_rgb(int label) {
  if (label <= kPartCount) {
    const Rgb8 c = kPartPalette[label];
    return {c.r, c.g, c.b};
  }
  return {90, 90, 90};  // scene objects
}

// Bones in the colour of the finger's middle segment, the palm in the palm colour.
cv::Scalar bone_colour(int joint) {
  const int finger = joint_finger(joint);
  const cv::Vec3b c = palette_rgb(finger < 0 ? kPartPalm : 2 + 3 * finger + 1);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

}  // namespace

cv::Mat3b make_preview(const cv::Mat1f& depth, const cv::Mat1b& labels,
                       const std::array<Eigen::Vector2d, kJointCount>& joints_uv,
                       const std::array<bool, kJointCount>& visible) {
  if (depth.empty() || depth.size() != labels.size())
    throw Error("preview: depth " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                " and labels " + std::to_string(labels.cols) + "x" + std::to_string(labels.rows) +
                ", expected equal non-empty sizes");
  const int w = depth.cols, h = depth.rows;
  cv::Mat3b out(h, 3 * w, cv::Vec3b(0, 0, 0));
  cv::Mat3b depth_panel = out(cv::Rect(0, 0, w, h));
  cv::Mat3b label_panel = out(cv::Rect(w, 0, w, h));
  cv::Mat3b skeleton_panel = out(cv::Rect(2 * w, 0, w, h));

  cv::Mat1b valid;
  const cv::Mat1b grey = depth_to_byte(depth, valid);
  cv::Mat3b coloured;
  cv::applyColorMap(grey, coloured, cv::COLORMAP_TURBO);
  cv::cvtColor(coloured, coloured, cv::COLOR_BGR2RGB);
  coloured.setTo(cv::Vec3b(0, 0, 0), ~valid);
  coloured.copyTo(depth_panel);

  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) label_panel(v, u) = palette_rgb(labels(v, u));

  cv::cvtColor(grey, skeleton_panel, cv::COLOR_GRAY2RGB);
  auto point = [&](int j) {
    return cv::Point2d(joints_uv[j].x(), joints_uv[j].y());
  };
  auto drawable = [&](int j) { return joints_uv[j].allFinite(); };
  // Sub-pixel drawing (shift 4) so that the overlay is where the joint projects, not a pixel off.
  constexpr int kShift = 4;
  const double scale = 1 << kShift;
  auto fixed = [&](const cv::Point2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x * scale)), static_cast<int>(std::lround(p.y * scale)));
  };
  const int radius = std::max(2, w / 160);
  for (int j = 1; j < kJointCount; ++j) {
    const int parent = joint_parent(j);
    if (parent < 0 || !drawable(j) || !drawable(parent)) continue;
    cv::line(skeleton_panel, fixed(point(parent)), fixed(point(j)), bone_colour(j), 1, cv::LINE_AA, kShift);
  }
  for (int j = 0; j < kJointCount; ++j) {
    if (!drawable(j)) continue;
    const cv::Scalar colour = bone_colour(j);
    cv::circle(skeleton_panel, fixed(point(j)), radius * (1 << kShift), colour,
               visible[j] ? cv::FILLED : 1, cv::LINE_AA, kShift);
  }
  return out;
}

void write_preview_png(const std::string& path, const cv::Mat1f& depth, const cv::Mat1b& labels,
                       const std::array<Eigen::Vector2d, kJointCount>& joints_uv,
                       const std::array<bool, kJointCount>& visible) {
  write_rgb_png(path, make_preview(depth, labels, joints_uv, visible));
}

}  // namespace handforge::render
