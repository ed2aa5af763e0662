#include "estimator/hsf/finger_golden_energy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace handforge::estimator {

namespace {

// A capsule's projection: the segment's image end points, depths and pixel radii.
struct ProjectedBone {
  Eigen::Vector2d a, b;
  double za = 0, zb = 0, radius_m = 0;
};

bool project_bone(const CapsuleBone& bone, const render::CameraIntrinsics& camera, ProjectedBone& out) {
  if (!(bone.from.z() > 1e-3) || !(bone.to.z() > 1e-3)) return false;
  out.a = camera.project(bone.from), out.b = camera.project(bone.to);
  out.za = bone.from.z(), out.zb = bone.to.z(), out.radius_m = bone.radius;
  return out.a.allFinite() && out.b.allFinite();
}

// Nearest surface of one capsule at pixel p, or +inf: the closest point of the projected segment
// gives the axis depth z and the pixel radius r f / z; the surface bulges toward the camera by
// sqrt(r^2 - d^2) at lateral distance d (d in m at depth z). Pixels outside are rejected before
// any square root (most of a finger's box).
double capsule_depth(const ProjectedBone& bone, const Eigen::Vector2d& p, double focal) {
  const Eigen::Vector2d ab = bone.b - bone.a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - bone.a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  const double z = bone.za + t * (bone.zb - bone.za);
  const double lateral2_m = (p - (bone.a + t * ab)).squaredNorm() * (z * z) / (focal * focal);
  const double radius2 = bone.radius_m * bone.radius_m;
  if (lateral2_m >= radius2) return std::numeric_limits<double>::infinity();
  return z - std::sqrt(radius2 - lateral2_m);
}

}  // namespace

FingerGoldenEnergy::FingerGoldenEnergy(const cv::Mat1f& depth, const render::CameraIntrinsics& camera, double tau)
    : depth_(depth), camera_(camera), tau_(tau) {}

double FingerGoldenEnergy::energy(std::span<const CapsuleBone> bones) const {
  std::array<ProjectedBone, 8> projected;
  size_t count = 0;
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const CapsuleBone& bone : bones) {
    if (count == projected.size() || !project_bone(bone, camera_, projected[count])) continue;
    const ProjectedBone& p = projected[count++];
    const double reach = p.radius_m * camera_.fx / std::min(p.za, p.zb);  // pixels
    const Eigen::Vector2d margin(reach, reach);
    lo = lo.cwiseMin(p.a.cwiseMin(p.b) - margin);
    hi = hi.cwiseMax(p.a.cwiseMax(p.b) + margin);
  }
  const int u0 = std::max(0, static_cast<int>(std::floor(lo.x()))), v0 = std::max(0, static_cast<int>(std::floor(lo.y())));
  const int u1 = std::min(depth_.cols - 1, static_cast<int>(std::ceil(hi.x())));
  const int v1 = std::min(depth_.rows - 1, static_cast<int>(std::ceil(hi.y())));
  double e = 0.0;
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      double nearest = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < count; ++i) nearest = std::min(nearest, capsule_depth(projected[i], Eigen::Vector2d(u, v), camera_.fx));
      if (!std::isfinite(nearest)) continue;
      const double observed = depth_(v, u);
      e += observed > 0 ? (std::min(std::abs(observed - nearest), tau_) - tau_) / tau_ : 1.0;
    }
  return e;
}

}  // namespace handforge::estimator
