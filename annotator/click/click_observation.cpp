#include "annotator/click/click_observation.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "render/hand/kinematics.h"

namespace handforge::annotator {

namespace {

std::string pixel_text(double u, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(u, v) = (%.1f, %.1f)", u, v);
  return buf;
}

}  // namespace

int ClickObservations::count(JointClick kind) const {
  int n = 0;
  for (const auto& j : joints) n += j.kind == kind;
  return n;
}

uint32_t ClickObservations::visible_mask() const {
  uint32_t m = 0;
  for (int j = 0; j < render::kJointCount; ++j)
    if (joints[j].kind == JointClick::kVisible) m |= 1u << j;
  return m;
}

uint32_t ClickObservations::occluded_mask() const {
  uint32_t m = 0;
  for (int j = 0; j < render::kJointCount; ++j)
    if (joints[j].kind == JointClick::kOccluded) m |= 1u << j;
  return m;
}

std::array<double, render::kJointCount> ClickObservationOptions::reference_joint_radii() {
  static const std::array<double, render::kJointCount> radii = render::make_rest_skeleton(render::HandShape{}).radius;
  return radii;
}

void ClickObservationOptions::validate() const {
  if (depth.radius_px < 0 || depth.radius_px > 20)
    throw Error("click depth radius_px = " + std::to_string(depth.radius_px) + ": expected 0..20 pixels");
  if (!(depth.surface_band_m > 0.0))
    throw Error("click depth surface_band_m = " + std::to_string(depth.surface_band_m) + ": expected > 0 m");
  for (int j = 0; j < render::kJointCount; ++j)
    if (!(centre_offset_m[j] >= 0.0 && centre_offset_m[j] <= 0.05))
      throw Error("click centre_offset_m[" + std::string(render::joint_name(j)) + "] = " +
                  std::to_string(centre_offset_m[j]) + ": expected 0..0.05 m");
}

void check_clicks_inside(const FrameClicks& clicks, const render::CameraIntrinsics& camera) {
  for (int j = 0; j < render::kJointCount; ++j) {
    const auto& c = clicks.joints[j];
    // Pixel (i, j) covers [i - 0.5, i + 0.5): a click anywhere on the image's pixels is inside.
    if (c && !(c->u >= -0.5 && c->u < camera.width - 0.5 && c->v >= -0.5 && c->v < camera.height - 0.5))
      throw Error(clicks.where + ": " + std::string(render::joint_name(j)) + " " + pixel_text(c->u, c->v) +
                  ": outside the " + std::to_string(camera.width) + "x" + std::to_string(camera.height) + " image");
  }
}

ClickObservations observe_clicks(const FrameClicks& clicks, const cv::Mat1f& depth_m,
                                 const render::CameraIntrinsics& camera, const ClickObservationOptions& options) {
  options.validate();
  if (depth_m.cols != camera.width || depth_m.rows != camera.height)
    throw Error(clicks.where + ": frame " + clicks.frame + " depth is " + std::to_string(depth_m.cols) + "x" +
                std::to_string(depth_m.rows) + ", expected the camera's " + std::to_string(camera.width) + "x" +
                std::to_string(camera.height));
  check_clicks_inside(clicks, camera);
  ClickObservations out;
  for (int j = 0; j < render::kJointCount; ++j) {
    const auto& c = clicks.joints[j];
    if (!c) continue;
    JointObservation& o = out.joints[j];
    o.uv = {c->u, c->v};
    o.kind = JointClick::kOccluded;
    if (!c->visible) continue;
    const auto z = click_depth(depth_m, c->u, c->v, options.depth);
    if (!z) {
      out.warnings.push_back(clicks.where + ": " + std::string(render::joint_name(j)) + " visible at " +
                             pixel_text(c->u, c->v) + " but no depth within " +
                             std::to_string(options.depth.radius_px) + " px: treated as occluded");
      continue;
    }
    o.kind = JointClick::kVisible;
    o.surface_depth_m = *z;
    o.xyz = camera.unproject(c->u, c->v, *z + options.centre_offset_m[j]);
  }
  return out;
}

}  // namespace handforge::annotator
