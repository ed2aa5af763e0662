#include "generator/sampling/placement.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace handforge::generator {

using namespace handforge::render;
using Eigen::Vector3d;

void PlacementOptions::validate() const {
  check_range("placement.distance_m", distance_m, 0.05, 20.0, "m");
  check_range("placement.u_fraction", u_fraction, 0.0, 1.0);
  check_range("placement.v_fraction", v_fraction, 0.0, 1.0);
  check_value("placement.margin_px", margin_px, 0.0, 1000.0, "px");
  if (max_attempts < 1 || max_attempts > 100000)
    throw Error("placement.max_attempts = " + std::to_string(max_attempts) +
                ": expected 1 .. 100000");
}

Vector3d palm_centre(const PosedSkeleton& p) {
  const auto& j = p.joints;
  return 0.5 * j[kWrist] + 0.125 * (j[kIndexMcp] + j[kMiddleMcp] + j[kRingMcp] + j[kLittleMcp]);
}

std::array<Sphere, kHandSphereCount> hand_spheres(const RestSkeleton& skeleton,
                                                  const PosedSkeleton& posed) {
  std::array<Sphere, kHandSphereCount> s;
  const auto& j = posed.joints;
  for (int k = 0; k < kJointCount; ++k) s[k] = {j[k], skeleton.radius[k]};
  // The palm is wider than the joint spheres: the default mesh's outline runs 0.355 x width beside
  // the wrist (0.65 x width is the index-to-little MCP spread) and ~1 cm beside the outer MCPs.
  const Vector3d across = j[kIndexMcp] - j[kLittleMcp];
  const double spread = across.norm();
  const Vector3d x = spread > 1e-9 ? Vector3d(across / spread) : Vector3d::UnitX();
  const double ratio = skeleton.radius[kMiddleMcp] / 0.0102;  // the width scale of the radii
  const double r_palm = 0.0135 * ratio;
  s[kJointCount + 0] = {j[kWrist] + 0.55 * spread * x, r_palm};
  s[kJointCount + 1] = {j[kWrist] - 0.55 * spread * x, r_palm};
  s[kJointCount + 2] = {j[kIndexMcp] + 0.006 * ratio * x, skeleton.radius[kIndexMcp]};
  s[kJointCount + 3] = {j[kLittleMcp] - 0.006 * ratio * x, skeleton.radius[kLittleMcp]};
  return s;
}

bool inside_image(const CameraIntrinsics& cam, const std::array<Sphere, kHandSphereCount>& spheres,
                  double margin, const Vector3d& offset) {
  const double u_lo = margin, u_hi = cam.width - 1.0 - margin;
  const double v_lo = margin, v_hi = cam.height - 1.0 - margin;
  for (const Sphere& s : spheres) {
    const Vector3d c = s.centre + offset;
    const double r = s.radius;
    const double z_near = c.z() - r, z_far = c.z() + r;
    if (z_near < 0.01) return false;
    // The cube [c - r, c + r] contains the sphere; x / z over the cube is extreme at its corners.
    const double x_lo = c.x() - r, x_hi = c.x() + r, y_lo = c.y() - r, y_hi = c.y() + r;
    const double xmin = std::min(x_lo / z_near, x_lo / z_far), xmax = std::max(x_hi / z_near, x_hi / z_far);
    const double ymin = std::min(y_lo / z_near, y_lo / z_far), ymax = std::max(y_hi / z_near, y_hi / z_far);
    if (cam.fx * xmin + cam.cx < u_lo || cam.fx * xmax + cam.cx > u_hi) return false;
    if (cam.fy * ymin + cam.cy < v_lo || cam.fy * ymax + cam.cy > v_hi) return false;
  }
  return true;
}

Placement place_hand(const PlacementOptions& o, const CameraIntrinsics& cam,
                     const RestSkeleton& skeleton, const HandPose& pose_in, uint64_t run_seed,
                     uint64_t index, uint64_t stream) {
  HandPose pose = pose_in;
  pose.translation.setZero();
  const PosedSkeleton posed = forward_kinematics(skeleton, pose);
  const auto spheres = hand_spheres(skeleton, posed);
  const Vector3d centre = palm_centre(posed);

  auto attempt = [&](double u, double v, double z, Placement& out) {
    const Vector3d target = cam.unproject(u, v, z);
    const Vector3d t = target - centre;
    if (!inside_image(cam, spheres, o.margin_px, t)) return false;
    out.translation = t;
    out.u = u;
    out.v = v;
    out.depth_m = z;
    return true;
  };
  Placement out;
  for (int k = 0; k < o.max_attempts; ++k) {
    Rng rng(stream_seed(run_seed, index, stream, static_cast<uint64_t>(k)));
    const double u = rng.uniform(o.u_fraction.min, o.u_fraction.max) * cam.width;
    const double v = rng.uniform(o.v_fraction.min, o.v_fraction.max) * cam.height;
    const double z = rng.uniform(o.distance_m.min, o.distance_m.max);
    if (attempt(u, v, z, out)) return out;
  }
  const double u = 0.5 * (o.u_fraction.min + o.u_fraction.max) * cam.width;
  const double v = 0.5 * (o.v_fraction.min + o.v_fraction.max) * cam.height;
  if (attempt(u, v, o.distance_m.max, out)) return out;
  std::ostringstream s;
  s << "placement: frame " << index << ": the hand does not fit inside the " << cam.width << "x"
    << cam.height << " image even at placement.distance_m.max = " << o.distance_m.max
    << " m; raise placement.distance_m or lower placement.margin_px";
  throw Error(s.str());
}

}  // namespace handforge::generator
