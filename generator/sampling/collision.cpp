#include "generator/sampling/collision.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "generator/sampling/range.h"

namespace handforge::generator {
namespace {

using Eigen::Vector3d;
using namespace handforge::render;

constexpr const char* kSegmentName[3][2] = {{"metacarpal", "proximal"},
                                            {"proximal", "middle"},
                                            {"distal", "distal"}};

struct Capsule {
  Vector3d a, b;
  double ra, rb;
  int finger;
  int k;  // 0..2 from the root
};

std::string segment_name(const Capsule& c) {
  return std::string(finger_name(c.finger)) + " " + kSegmentName[c.k][c.finger == kThumb ? 0 : 1];
}

// Closest points of segments p1-q1 and p2-q2 (Ericson, Real-Time Collision Detection §5.1.9):
// returns the squared distance and the parameters s, t of the closest points.
double closest_segments(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2,
                        const Vector3d& q2, double& s, double& t) {
  const Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-18;
  if (a <= kEps && e <= kEps) {
    s = t = 0.0;
    return r.squaredNorm();
  }
  if (a <= kEps) {
    s = 0.0;
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      t = 0.0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p1 + d1 * s - (p2 + d2 * t)).squaredNorm();
}

// A convex polygon prepared for signed distances: vertices, edges and outward unit normals.
class ConvexPolygon {
 public:
  explicit ConvexPolygon(const std::array<Eigen::Vector2d, 6>& v) : v_(v) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& q : v) c += q / 6.0;
    lo_ = hi_ = v[0];
    for (size_t i = 0; i < v.size(); ++i) {
      e_[i] = v[(i + 1) % v.size()] - v[i];
      n_[i] = Eigen::Vector2d(e_[i].y(), -e_[i].x()).normalized();
      if (n_[i].dot(c - v[i]) > 0.0) n_[i] = -n_[i];
      lo_ = lo_.cwiseMin(v[i]);
      hi_ = hi_.cwiseMax(v[i]);
    }
  }
  // Signed distance of p (negative inside).
  double distance(const Eigen::Vector2d& p) const {
    double inside = -1e9, outside = 1e9;
    for (size_t i = 0; i < v_.size(); ++i) inside = std::max(inside, n_[i].dot(p - v_[i]));
    if (inside <= 0.0) return inside;
    for (size_t i = 0; i < v_.size(); ++i) {
      const Eigen::Vector2d w = p - v_[i];
      const double t = std::clamp(w.dot(e_[i]) / e_[i].squaredNorm(), 0.0, 1.0);
      outside = std::min(outside, (w - t * e_[i]).norm());
    }
    return outside;
  }
  // A lower bound of the distance (0 inside the bounding box), for cheap rejection.
  double box_gap(const Eigen::Vector2d& p) const {
    return (lo_ - p).cwiseMax(p - hi_).cwiseMax(0.0).norm();
  }

 private:
  std::array<Eigen::Vector2d, 6> v_, e_, n_;
  Eigen::Vector2d lo_, hi_;
};

// Signed distance to the palm core: the polygon extruded over |z - z0| <= h.
double palm_distance(const ConvexPolygon& polygon, double z0, double h, const Vector3d& p,
                     double bound) {
  const double across = std::abs(p.z() - z0) - h;
  if (across >= bound) return across;  // clear of the slab: no need for the outline
  const Eigen::Vector2d xy = p.head<2>();
  if (polygon.box_gap(xy) >= bound) return bound;
  const Eigen::Vector2d q(polygon.distance(xy), across);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

}  // namespace

void CollisionOptions::validate() const {
  check_value("collision.tolerance_m", tolerance_m, 0.0, 0.02, "m");
  check_value("collision.thumb_tolerance_m", thumb_tolerance_m, 0.0, 0.02, "m");
  check_value("collision.radius_scale", radius_scale, 1e-3, 1.0);
  check_value("collision.palm_half_thickness_m", palm_half_thickness_m, 0.0, 0.03, "m");
}

bool self_intersects(const RestSkeleton& skeleton_in, const HandPose& pose_in,
                     const CollisionOptions& o, Contact* contact) {
  // Test the right-hand version in the wrist frame: mirroring preserves every distance.
  const RestSkeleton* skeleton = &skeleton_in;
  RestSkeleton right;
  if (skeleton_in.side == Side::kLeft) {
    right = skeleton_in;
    right.side = Side::kRight;
    skeleton = &right;
  }
  HandPose pose = pose_in;
  pose.translation.setZero();
  pose.rotation.setIdentity();
  const PosedSkeleton posed = forward_kinematics(*skeleton, pose);
  const Eigen::Isometry3d to_wrist = posed.frames[kWrist].inverse();
  const auto& rad = skeleton->radius;

  std::array<Capsule, 15> caps;
  for (int f = 0; f < kFingerCount; ++f) {
    const int root = finger_root_joint(f);
    for (int k = 0; k < 3; ++k) {
      Capsule& c = caps[3 * f + k];
      c.finger = f;
      c.k = k;
      c.a = to_wrist * posed.joints[root + k];
      c.b = to_wrist * posed.joints[root + k + 1];
      c.ra = o.radius_scale * rad[root + k];
      c.rb = o.radius_scale * rad[root + k + 1];
      if (k == 2) {
        const Vector3d d = c.b - c.a;
        const double len = d.norm();
        if (len > rad[root + 3]) c.b -= d * (rad[root + 3] / len);
      }
    }
  }

  // The deepest contact by its excess over the tolerance of its pair.
  double worst_excess = 0.0, worst_depth = 0.0;
  const Capsule* wa = nullptr;
  const Capsule* wb = nullptr;
  for (int i = 0; i < 15; ++i) {
    const double tolerance = caps[i].finger == kThumb ? o.thumb_tolerance_m : o.tolerance_m;
    for (int j = 3 * (caps[i].finger + 1); j < 15; ++j) {
      const Capsule &p = caps[i], &q = caps[j];
      // Cheap reject on bounding spheres of the two capsules.
      const double reach_p = 0.5 * (p.b - p.a).norm() + std::max(p.ra, p.rb);
      const double reach_q = 0.5 * (q.b - q.a).norm() + std::max(q.ra, q.rb);
      const double centre = (0.5 * (p.a + p.b - q.a - q.b)).norm();
      if (reach_p + reach_q - centre - tolerance <= worst_excess) continue;
      double s, t;
      const double d = std::sqrt(closest_segments(p.a, p.b, q.a, q.b, s, t));
      const double depth = p.ra + s * (p.rb - p.ra) + q.ra + t * (q.rb - q.ra) - d;
      if (depth - tolerance > worst_excess) {
        worst_excess = depth - tolerance;
        worst_depth = depth;
        wa = &p;
        wb = &q;
      }
    }
  }

  const Capsule* palm_hit = nullptr;
  if (o.check_palm) {
    // Palm core outline (wrist frame, x-y): beside the wrist under the index and little MCPs, then
    // each long finger's MCP moved one MCP radius towards the wrist, so that a proximal phalanx
    // flexed by 90 deg just touches it.
    const auto& off = skeleton->offset;
    const ConvexPolygon polygon({
        Eigen::Vector2d(off[kLittleMcp].x(), 0.0),
        Eigen::Vector2d(off[kIndexMcp].x(), 0.0),
        Eigen::Vector2d(off[kIndexMcp].x(), off[kIndexMcp].y() + rad[kIndexMcp]),
        Eigen::Vector2d(off[kMiddleMcp].x(), off[kMiddleMcp].y() + rad[kMiddleMcp]),
        Eigen::Vector2d(off[kRingMcp].x(), off[kRingMcp].y() + rad[kRingMcp]),
        Eigen::Vector2d(off[kLittleMcp].x(), off[kLittleMcp].y() + rad[kLittleMcp])});
    const double width_ratio = rad[kMiddleMcp] / 0.0102;  // radii scale with the hand width
    const double h = o.palm_half_thickness_m * width_ratio, z0 = -0.003 * width_ratio;
    for (const Capsule& c : caps) {
      if (c.finger == kThumb && c.k == 0) continue;
      constexpr int kSamples = 6;
      for (int n = 0; n <= kSamples; ++n) {
        const double t = static_cast<double>(n) / kSamples;
        const double r = c.ra + t * (c.rb - c.ra);
        // Only distances below r - tolerance matter; larger ones may be reported as a bound.
        const double depth = r - palm_distance(polygon, z0, h, c.a + t * (c.b - c.a),
                                               r - o.tolerance_m - worst_excess);
        if (depth - o.tolerance_m > worst_excess) {
          worst_excess = depth - o.tolerance_m;
          worst_depth = depth;
          palm_hit = &c;
          wa = wb = nullptr;
        }
      }
    }
  }

  if (!wa && !palm_hit) return false;
  if (contact) {
    contact->depth_m = worst_depth;
    contact->what = palm_hit ? segment_name(*palm_hit) + " x palm"
                             : segment_name(*wa) + " x " + segment_name(*wb);
  }
  return true;
}

}  // namespace handforge::generator
