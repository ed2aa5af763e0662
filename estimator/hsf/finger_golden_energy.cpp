#include "estimator/hsf/finger_golden_energy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace handforge::estimator {

namespace {

// A capsule's projection: the segment's image end points, depths and pixel radii.
struct ProjectedBone {
  Eigen::Vector2d a, b, ab;  // ab = b - a
  double za = 0, zb = 0, radius_m = 0, length2 = 0;
  double reach = 0;  // pixels: the widest the capsule is in the image, at its nearer end
};

bool project_bone(const CapsuleBone& bone, const render::CameraIntrinsics& camera, ProjectedBone& out) {
  if (!(bone.from.z() > 1e-3) || !(bone.to.z() > 1e-3)) return false;
  out.a = camera.project(bone.from), out.b = camera.project(bone.to);
  out.ab = out.b - out.a, out.length2 = out.ab.squaredNorm();
  out.za = bone.from.z(), out.zb = bone.to.z(), out.radius_m = bone.radius;
  out.reach = out.radius_m * camera.fx / std::min(out.za, out.zb);
  return out.a.allFinite() && out.b.allFinite();
}

// Nearest surface of one capsule at pixel p, or +inf: the closest point of the projected segment
// gives the axis depth z and the pixel radius r f / z; the surface bulges toward the camera by
// sqrt(r^2 - d^2) at lateral distance d (d in m at depth z). Pixels outside are rejected before
// any square root.
double capsule_depth(const ProjectedBone& bone, const Eigen::Vector2d& p, double focal) {
  const double t = bone.length2 > 0 ? std::clamp((p - bone.a).dot(bone.ab) / bone.length2, 0.0, 1.0) : 0.0;
  const double z = bone.za + t * (bone.zb - bone.za);
  const double lateral2_m = (p - (bone.a + t * bone.ab)).squaredNorm() * (z * z) / (focal * focal);
  const double radius2 = bone.radius_m * bone.radius_m;
  if (lateral2_m >= radius2) return std::numeric_limits<double>::infinity();
  return z - std::sqrt(radius2 - lateral2_m);
}

// Columns [lo, hi] of a row, empty when lo > hi.
struct ColumnSpan {
  int lo = 1, hi = 0;
};

// The columns of row v within [u0, u1] that the bone can cover. A covered pixel lies within
// `reach` pixels of the segment (its pixel radius r f / z is largest at the nearer end), so of a
// point of the segment at most `reach` rows away, hence in that stretch's columns widened by
// `reach`; one pixel more absorbs rounding.
ColumnSpan row_span(const ProjectedBone& bone, int v, int u0, int u1) {
  const double reach = bone.reach + 1.0, dy = bone.ab.y();
  double t0 = 0.0, t1 = 1.0;
  if (std::abs(dy) > 1e-9) {
    t0 = (v - reach - bone.a.y()) / dy, t1 = (v + reach - bone.a.y()) / dy;
    if (t0 > t1) std::swap(t0, t1);
    t0 = std::max(t0, 0.0), t1 = std::min(t1, 1.0);
    if (t0 > t1) return {};
  } else if (std::abs(v - bone.a.y()) > reach) {
    return {};
  }
  const double x0 = bone.a.x() + t0 * bone.ab.x(), x1 = bone.a.x() + t1 * bone.ab.x();
  return {std::max(u0, static_cast<int>(std::floor(std::min(x0, x1) - reach))),
          std::min(u1, static_cast<int>(std::ceil(std::max(x0, x1) + reach)))};
}

// The bones of one evaluation and the box of pixels they can cover.
struct ProjectedFinger {
  std::array<ProjectedBone, 8> bones;
  size_t count = 0;
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;
};

ProjectedFinger project_finger(std::span<const CapsuleBone> bones, const render::CameraIntrinsics& camera, const cv::Size& image) {
  ProjectedFinger f;
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const CapsuleBone& bone : bones) {
    if (f.count == f.bones.size() || !project_bone(bone, camera, f.bones[f.count])) continue;
    const ProjectedBone& p = f.bones[f.count++];
    const Eigen::Vector2d margin(p.reach, p.reach);
    lo = lo.cwiseMin(p.a.cwiseMin(p.b) - margin);
    hi = hi.cwiseMax(p.a.cwiseMax(p.b) + margin);
  }
  f.u0 = std::max(0, static_cast<int>(std::floor(lo.x()))), f.v0 = std::max(0, static_cast<int>(std::floor(lo.y())));
  f.u1 = std::min(image.width - 1, static_cast<int>(std::ceil(hi.x())));
  f.v1 = std::min(image.height - 1, static_cast<int>(std::ceil(hi.y())));
  return f;
}

}  // namespace

FingerGoldenEnergy::FingerGoldenEnergy(const cv::Mat1f& depth, const render::CameraIntrinsics& camera, double tau)
    : depth_(depth), camera_(camera), tau_(tau) {}

// The bones' box in image order, each row only over the columns some bone can cover (row_span),
// each pixel asking only the bones whose columns hold it: what is skipped is what no bone covers,
// so the sum has the same terms in the same order as over the whole box, bit for bit. A finger's
// box is mostly uncovered, a diagonal or wild sample's most of all.
double FingerGoldenEnergy::energy(std::span<const CapsuleBone> bones) const {
  const ProjectedFinger f = project_finger(bones, camera_, depth_.size());
  std::array<ColumnSpan, 8> spans;
  double e = 0.0;
  for (int v = f.v0; v <= f.v1; ++v) {
    ColumnSpan row{f.u1 + 1, f.u0 - 1};
    for (size_t i = 0; i < f.count; ++i) {
      spans[i] = row_span(f.bones[i], v, f.u0, f.u1);
      if (spans[i].lo <= spans[i].hi) row.lo = std::min(row.lo, spans[i].lo), row.hi = std::max(row.hi, spans[i].hi);
    }
    for (int u = row.lo; u <= row.hi; ++u) {
      double nearest = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < f.count; ++i)
        if (u >= spans[i].lo && u <= spans[i].hi)
          nearest = std::min(nearest, capsule_depth(f.bones[i], Eigen::Vector2d(u, v), camera_.fx));
      if (!std::isfinite(nearest)) continue;
      const double observed = depth_(v, u);
      e += observed > 0 ? (std::min(std::abs(observed - nearest), tau_) - tau_) / tau_ : 1.0;
    }
  }
  return e;
}

}  // namespace handforge::estimator
