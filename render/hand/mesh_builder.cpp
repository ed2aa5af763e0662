#include "render/hand/mesh_builder.h"

#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/Surface_mesh_vertex_base_3.h>
#include <CGAL/Surface_mesh_cell_base_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_with_circumcenter_3.h>
#include <CGAL/make_surface_mesh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "core/error.h"

namespace handforge::render {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// Flesh primitives: 0 palm, 1..15 the finger bones' tapered capsules, 16 the forearm stub.
constexpr int kPrimitiveCount = kBoneCount + 1;
constexpr int kPrimitiveForearm = kBoneCount;
using PrimitiveDistances = std::array<double, kPrimitiveCount>;
constexpr double kCreaseBlend = 0.002;  // m, fillet between touching adjacent fingers

// Polynomial smooth minimum (Quilez): equals min(a, b) when |a - b| >= k and rounds the crease
// between two fields with a fillet of about k.
double smooth_min(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * h * h * k;
}

// Exact distance to a round cone: spheres of radius ra at a and rb at b and their tangent cone
// (Quilez), i.e. a capsule tapering from ra to rb.
double round_cone(const Vector3d& p, const Vector3d& a, const Vector3d& b, double ra, double rb) {
  const Vector3d ba = b - a;
  const double l2 = ba.squaredNorm();
  const double rr = ra - rb;
  const double a2 = l2 - rr * rr;
  const double il2 = 1.0 / l2;
  const Vector3d pa = p - a;
  const double y = pa.dot(ba);
  const double z = y - l2;
  const double x2 = (pa * l2 - ba * y).squaredNorm();
  const double y2 = y * y * l2;
  const double z2 = z * z * l2;
  const double k = (rr > 0 ? 1.0 : (rr < 0 ? -1.0 : 0.0)) * rr * rr * x2;
  if ((z > 0 ? 1.0 : (z < 0 ? -1.0 : 0.0)) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - rb;
  if ((y > 0 ? 1.0 : (y < 0 ? -1.0 : 0.0)) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - ra;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - ra;
}

// Signed distance to a simple polygon in the plane (Quilez's winding-number form).
double polygon_distance(const std::vector<Vector2d>& v, const Vector2d& p) {
  double d = (p - v[0]).squaredNorm();
  double s = 1.0;
  for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i, ++i) {
    const Vector2d e = v[j] - v[i];
    const Vector2d w = p - v[i];
    const Vector2d b = w - e * std::clamp(w.dot(e) / e.squaredNorm(), 0.0, 1.0);
    d = std::min(d, b.squaredNorm());
    const bool c1 = p.y() >= v[i].y(), c2 = p.y() < v[j].y();
    const bool c3 = e.x() * w.y() > e.y() * w.x();
    if ((c1 && c2 && c3) || (!c1 && !c2 && !c3)) s = -s;
  }
  return s * std::sqrt(d);
}

// Rounded intersection of two fields: the corner between them rounded with radius r.
double rounded_intersection(double a, double b, double r) {
  const Vector2d q(std::max(a + r, 0.0), std::max(b + r, 0.0));
  return q.norm() + std::min(std::max(a + r, b + r), 0.0) - r;
}

// The implicit hand: every primitive in the model frame of the reference right hand at rest.
class HandField {
 public:
  HandField(const MeshBuildOptions& o, const RestSkeleton& skeleton) : o_(o) {
    const PosedSkeleton rest = forward_kinematics(skeleton, HandPose{});
    const auto& j = rest.joints;
    const auto& r = skeleton.radius;
    const double width = kReferenceHandWidth * skeleton.bone_scale[0].x();

    // Palm: a slab rounded with radius palm_round_ around a convex polygon through the wrist and
    // the four MCPs (inset by the rounding), so that its outline passes ~3 mm beyond the MCP
    // centres and ~1 cm beside the index and little MCPs (metacarpal breadth ~ hand width).
    palm_round_ = std::min(0.011, 0.45 * o.palm_thickness);
    palm_half_core_ = 0.5 * o.palm_thickness - palm_round_;
    palm_z_ = -0.003;  // the palm is deeper on the palmar (-z) side of the metacarpals
    const double wrist_half = 0.355 * width;
    const double distal = palm_round_ - 0.003;
    palm_polygon_ = {
        {-(wrist_half - palm_round_), 0.0},
        {wrist_half - palm_round_, 0.0},
        {j[kIndexMcp].x() + 0.001, j[kIndexMcp].y() + distal},
        {j[kMiddleMcp].x(), j[kMiddleMcp].y() + distal},
        {j[kRingMcp].x(), j[kRingMcp].y() + distal},
        {j[kLittleMcp].x() + 0.001, j[kLittleMcp].y() + distal},
    };

    // Finger bones: tapered capsules between a joint and its child with the joint radii; the
    // distal capsule ends one tip radius short of the tip joint so that the tip lies on the skin.
    for (int b = 1; b < kBoneCount; ++b) {
      const int ja = bone_joint(b), jb = ja + 1;
      Bone& bone = bones_[b];
      bone.a = j[ja];
      bone.b = j[jb];
      bone.ra = r[ja];
      bone.rb = r[jb];
      if (joint_index_in_finger(jb) == 3)
        bone.b -= (bone.b - bone.a).normalized() * bone.rb;
    }

    // Forearm stub: an elliptic cylinder from inside the palm to forearm_length below the wrist,
    // widening slightly away from the wrist, its end rounded.
    forearm_start_ = -0.012;
    forearm_end_ = o.forearm_length;
    forearm_half_width_ = {0.33 * width, 0.36 * width};
    forearm_half_depth_ = {0.0145, 0.0185};
  }

  // Distance to every primitive (see kPrimitiveCount).
  void primitives(const Vector3d& p, PrimitiveDistances& d) const {
    d[0] = palm(p);
    for (int b = 1; b < kBoneCount; ++b) {
      const Bone& bone = bones_[b];
      d[b] = round_cone(p, bone.a, bone.b, bone.ra, bone.rb);
    }
    d[kPrimitiveForearm] = forearm(p);
  }

  // The smooth union: each finger's proximal capsule, the thumb metacarpal and the forearm blend
  // into the palm with their own radius; capsules of one finger share the sphere at their joint,
  // so a plain minimum joins them smoothly, and different fingers never blend with each other.
  double operator()(const Vector3d& p) const {
    PrimitiveDistances d;
    primitives(p, d);
    double f = smooth_min(d[0], d[kPrimitiveForearm], o_.forearm_blend);
    for (int finger = 0; finger < kFingerCount; ++finger) {
      const int b = joint_bone(finger_root_joint(finger));
      const double k = finger == kThumb ? o_.thenar_blend : o_.finger_blend;
      f = std::min({f, smooth_min(d[0], d[b], k), d[b + 1], d[b + 2]});
    }
    // Where two adjacent proximal phalanges touch near their base, round the crease between them
    // with a 2 mm fillet (it only bridges gaps under 1 mm): a knife-sharp crease makes the mesher
    // leave slivers there.
    for (int finger = kIndex; finger < kLittle; ++finger) {
      const int a = joint_bone(finger_root_joint(finger)), b = joint_bone(finger_root_joint(finger + 1));
      f = std::min(f, smooth_min(d[a], d[b], kCreaseBlend));
    }
    return f;
  }

  // Interior points to seed the mesher from: the middle of every primitive.
  std::vector<Vector3d> seeds() const {
    std::vector<Vector3d> s;
    s.emplace_back(0.0, 0.5 * (palm_polygon_[0].y() + palm_polygon_[3].y()), palm_z_);
    for (int b = 1; b < kBoneCount; ++b) s.push_back(0.5 * (bones_[b].a + bones_[b].b));
    s.emplace_back(0.0, 0.5 * (forearm_start_ + forearm_end_), palm_z_);
    return s;
  }
  Vector3d centre() const { return seeds().front(); }
  // Below this y (m, towards the forearm) the skin is part 17: 8 mm past the wrist joint.
  double wrist_crease_y() const { return 0.008; }

 private:
  struct Bone {
    Vector3d a, b;
    double ra = 0.0, rb = 0.0;
  };

  double palm(const Vector3d& p) const {
    const double in_plane = polygon_distance(palm_polygon_, Vector2d(p.x(), p.y()));
    const double across = std::abs(p.z() - palm_z_) - palm_half_core_;
    return rounded_intersection(in_plane - palm_round_, across - palm_round_, palm_round_);
  }

  double forearm(const Vector3d& p) const {
    const double t = std::clamp((p.y() - forearm_start_) / (forearm_end_ - forearm_start_), 0.0, 1.0);
    const double a = forearm_half_width_[0] + t * (forearm_half_width_[1] - forearm_half_width_[0]);
    const double c = forearm_half_depth_[0] + t * (forearm_half_depth_[1] - forearm_half_depth_[0]);
    // First-order distance to the ellipse x^2/a^2 + z^2/c^2 = 1 (Quilez's ellipsoid bound).
    const Vector2d q(p.x(), p.z() - palm_z_);
    const double k0 = Vector2d(q.x() / a, q.y() / c).norm();
    const double k1 = Vector2d(q.x() / (a * a), q.y() / (c * c)).norm();
    const double radial = k1 > 0.0 ? k0 * (k0 - 1.0) / k1 : -std::min(a, c);
    const double axial = std::max(p.y() - forearm_end_, forearm_start_ - p.y());
    return rounded_intersection(radial, axial, 0.006);
  }

  MeshBuildOptions o_;
  std::vector<Vector2d> palm_polygon_;
  double palm_round_ = 0.0, palm_half_core_ = 0.0, palm_z_ = 0.0;
  std::array<Bone, kBoneCount> bones_{};
  double forearm_start_ = 0.0, forearm_end_ = 0.0;
  std::array<double, 2> forearm_half_width_{}, forearm_half_depth_{};
};

// Adds an insertion time stamp to a CGAL vertex or cell base. CGAL's containers then order handles
// by insertion time instead of by memory address; the surface mesher keeps its refinement queues in
// handle-ordered sets, so without this its output depends on where the allocator put things
// (different on a second build in the same process).
template <class Base>
class TimeStamped : public Base {
 public:
  using Has_timestamp = CGAL::Tag_true;
  template <class Tds2>
  struct Rebind_TDS {
    using Other = TimeStamped<typename Base::template Rebind_TDS<Tds2>::Other>;
  };
  using Base::Base;
  std::size_t time_stamp() const { return time_stamp_; }
  void set_time_stamp(std::size_t ts) { time_stamp_ = ts; }

 private:
  std::size_t time_stamp_ = std::size_t(-1);
};

// CGAL surface mesher types: CGAL's default surface-mesher triangulation
// (Surface_mesh_default_triangulation_3) with time-stamped vertices and cells.
using Kernel = CGAL::Robust_circumcenter_traits_3<CGAL::Exact_predicates_inexact_constructions_kernel>;
using Vb = TimeStamped<CGAL::Surface_mesh_vertex_base_3<Kernel>>;
using Cb = TimeStamped<CGAL::Delaunay_triangulation_cell_base_with_circumcenter_3<
    Kernel, CGAL::Surface_mesh_cell_base_3<Kernel>>>;
using Tr = CGAL::Delaunay_triangulation_3<Kernel, CGAL::Triangulation_data_structure_3<Vb, Cb>>;
using C2t3 = CGAL::Complex_2_in_triangulation_3<Tr>;
using GT = Tr::Geom_traits;
using Point3 = GT::Point_3;

struct FieldFunction {
  const HandField* field;
  GT::FT operator()(const Point3& p) const { return (*field)(Vector3d(p.x(), p.y(), p.z())); }
};

Vector3d to_eigen(const Point3& p) { return {p.x(), p.y(), p.z()}; }

// Deterministic initial surface points (CGAL's own use a time-seeded random generator): from each
// primitive's interior seed along 14 fixed directions to the first sign change of the field, then
// bisection; only crossings at least 60 degrees from tangent are kept.
std::vector<Point3> initial_points(const HandField& field) {
  std::vector<Vector3d> dirs;
  for (int i = 0; i < 3; ++i)
    for (int s = -1; s <= 1; s += 2) {
      Vector3d d = Vector3d::Zero();
      d[i] = s;
      dirs.push_back(d);
    }
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = -1; sy <= 1; sy += 2)
      for (int sz = -1; sz <= 1; sz += 2) dirs.push_back(Vector3d(sx, sy, sz).normalized());
  std::vector<Point3> out;
  for (const Vector3d& seed : field.seeds()) {
    if (field(seed) >= 0.0) continue;
    for (const Vector3d& d : dirs) {
      double lo = 0.0, hi = -1.0;
      for (double t = 0.0005; t < 0.3; t += 0.0005)
        if (field(seed + t * d) > 0.0) {
          hi = t;
          break;
        }
      if (hi < 0.0) continue;
      lo = hi - 0.0005;
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        (field(seed + mid * d) > 0.0 ? hi : lo) = mid;
      }
      const Vector3d q = seed + 0.5 * (lo + hi) * d;
      // Skip rays that graze the surface: their crossing is ill-conditioned, and the mesher
      // refines endlessly around such a point.
      constexpr double h = 1e-5;
      if ((field(q + h * d) - field(q - h * d)) / (2.0 * h) < 0.5) continue;
      out.emplace_back(q.x(), q.y(), q.z());
    }
  }
  return out;
}

// Orients all triangles consistently by propagating the orientation of triangle 0 across shared
// edges (breadth first, in index order), then flips everything if the enclosed signed volume is
// negative, so triangles are counter-clockwise seen from outside. (Per-triangle tests against the
// field's gradient fail in the sharp creases where two fingers touch.) Requires a 2-manifold.
void orient_outward(const std::vector<Vector3d>& positions, std::vector<std::array<int, 3>>& faces) {
  struct EdgeUse {
    uint64_t key;
    int face;
    bool operator<(const EdgeUse& o) const { return key != o.key ? key < o.key : face < o.face; }
  };
  std::vector<EdgeUse> uses;
  uses.reserve(faces.size() * 3);
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = faces[f][k], b = faces[f][(k + 1) % 3];
      uses.push_back({std::min(a, b) << 32 | std::max(a, b), f});
    }
  std::sort(uses.begin(), uses.end());
  auto other_face = [&](int a, int b, int f) {
    const uint64_t key = static_cast<uint64_t>(std::min(a, b)) << 32 | static_cast<uint64_t>(std::max(a, b));
    auto it = std::lower_bound(uses.begin(), uses.end(), EdgeUse{key, -1});
    for (; it != uses.end() && it->key == key; ++it)
      if (it->face != f) return it->face;
    return -1;
  };
  auto has_directed = [&](int f, int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (faces[f][k] == a && faces[f][(k + 1) % 3] == b) return true;
    return false;
  };
  std::vector<char> done(faces.size(), 0);
  std::vector<int> queue;
  for (int start = 0; start < static_cast<int>(faces.size()); ++start) {
    if (done[start]) continue;
    done[start] = 1;
    queue.assign(1, start);
    for (size_t q = 0; q < queue.size(); ++q) {
      const int f = queue[q];
      for (int k = 0; k < 3; ++k) {
        const int a = faces[f][k], b = faces[f][(k + 1) % 3];
        const int g = other_face(a, b, f);
        if (g < 0 || done[g]) continue;
        if (has_directed(g, a, b)) std::swap(faces[g][1], faces[g][2]);  // must run b -> a
        done[g] = 1;
        queue.push_back(g);
      }
    }
  }
  double volume = 0.0;
  for (const auto& t : faces)
    volume += positions[t[0]].dot(positions[t[1]].cross(positions[t[2]])) / 6.0;
  if (volume < 0.0)
    for (auto& t : faces) std::swap(t[1], t[2]);
}

// Runs the CGAL surface mesher and extracts an indexed, outward-oriented triangle list.
void mesh_surface(const HandField& field, const MeshBuildOptions& o, HandMesh& mesh) {
  Tr tr;
  C2t3 c2t3(tr);
  const std::vector<Point3> points = initial_points(field);
  tr.insert(points.begin(), points.end());

  const Vector3d c = field.centre();
  const double radius = 0.2 + o.forearm_length;  // encloses the whole hand around the palm centre
  using Surface = CGAL::Implicit_surface_3<GT, FieldFunction>;
  // The bisection error bound is relative to the bounding radius: 1e-5 * 0.25 m = 2.5 um.
  Surface surface(FieldFunction{&field}, GT::Sphere_3(Point3(c.x(), c.y(), c.z()), radius * radius),
                  1e-5);
  CGAL::Surface_mesh_default_criteria_3<Tr> criteria(o.angle_bound, o.resolution, o.distance_bound);
  CGAL::make_surface_mesh(c2t3, surface, criteria, CGAL::Manifold_tag(), 0);

  // Vertices are numbered in order of first use by the complex's facets, which CGAL visits in
  // its containers' (deterministic) order.
  std::map<Tr::Vertex_handle, int> index;  // only looked up, never iterated
  std::vector<Vector3d> positions;
  std::vector<std::array<int, 3>> faces;
  for (auto f = c2t3.facets_begin(); f != c2t3.facets_end(); ++f) {
    const Tr::Cell_handle cell = f->first;
    const int i = f->second;
    std::array<int, 3> tri;
    for (int k = 0; k < 3; ++k) {
      const Tr::Vertex_handle v = cell->vertex(tr.vertex_triple_index(i, k));
      auto [it, inserted] = index.emplace(v, static_cast<int>(positions.size()));
      if (inserted) positions.push_back(to_eigen(v->point()));
      tri[k] = it->second;
    }
    faces.push_back(tri);
  }
  orient_outward(positions, faces);
  mesh.vertices.resize(static_cast<Eigen::Index>(positions.size()), 3);
  for (size_t v = 0; v < positions.size(); ++v)
    mesh.vertices.row(static_cast<Eigen::Index>(v)) = positions[v].cast<float>().transpose();
  mesh.triangles.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t t = 0; t < faces.size(); ++t)
    for (int k = 0; k < 3; ++k) mesh.triangles(static_cast<Eigen::Index>(t), k) = faces[t][k];
}

// Parent bone in the kinematic tree (-1 for the wrist bone).
int parent_bone(int b) { return b == 0 ? -1 : joint_bone(joint_parent(bone_joint(b))); }

// Skin weights and part of each vertex from its distances to the primitives.
//  - Part: the nearest primitive (palm = part 1, bone b = part b + 1), except that palm skin past
//    the wrist crease is the forearm stub (part 17).
//  - Weights: w_b = exp(-((d_b - d_min) / falloff)^2), d_b the distance to bone b's flesh (palm
//    and forearm both belong to bone 0), limited to the nearest bone, its parent and children, and
//    its siblings scaled by the parent's weight (so the web between two fingers follows both, but
//    the side of a finger never follows its neighbour); top 4, normalised, sorted descending.
void assign_weights_and_parts(const HandField& field, const MeshBuildOptions& o, HandMesh& mesh) {
  const int n = mesh.vertex_count();
  mesh.bone_index.setZero(n, kMaxInfluences);
  mesh.bone_weight.setZero(n, kMaxInfluences);
  mesh.vertex_part.assign(n, 0);
  PrimitiveDistances d;
  for (int v = 0; v < n; ++v) {
    const Vector3d p = mesh.vertices.row(v).cast<double>().transpose();
    field.primitives(p, d);
    int nearest_primitive = 0;
    for (int k = 1; k < kPrimitiveCount; ++k)
      if (d[k] < d[nearest_primitive]) nearest_primitive = k;
    // The forearm is cut from the palm at the wrist crease (a plane), not where the two blended
    // primitives happen to be nearest, which would give a ragged border.
    if (nearest_primitive == kPrimitiveForearm) nearest_primitive = 0;
    const bool forearm = p.y() > field.wrist_crease_y() && nearest_primitive == 0;
    mesh.vertex_part[v] =
        static_cast<uint8_t>(forearm ? kPartForearm : bone_part(nearest_primitive));

    std::array<double, kBoneCount> bone_d;
    bone_d[0] = std::min(d[0], d[kPrimitiveForearm]);
    for (int b = 1; b < kBoneCount; ++b) bone_d[b] = d[b];
    int nearest = 0;
    for (int b = 1; b < kBoneCount; ++b)
      if (bone_d[b] < bone_d[nearest]) nearest = b;
    std::array<double, kBoneCount> raw;
    for (int b = 0; b < kBoneCount; ++b) {
      const double x = (bone_d[b] - bone_d[nearest]) / o.weight_falloff;
      raw[b] = std::exp(-x * x);
    }
    std::array<double, kBoneCount> w{};
    for (int b = 0; b < kBoneCount; ++b) {
      if (b == nearest || b == parent_bone(nearest) || parent_bone(b) == nearest)
        w[b] = raw[b];
      else if (parent_bone(b) == parent_bone(nearest) && parent_bone(b) >= 0)
        w[b] = raw[b] * raw[parent_bone(b)];
    }
    std::array<int, kBoneCount> order;
    for (int b = 0; b < kBoneCount; ++b) order[b] = b;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return w[a] > w[b]; });
    double total = 0.0;
    int used = 0;
    for (; used < kMaxInfluences && w[order[used]] >= 1e-4; ++used) total += w[order[used]];
    for (int k = 0; k < used; ++k) {
      mesh.bone_index(v, k) = static_cast<uint8_t>(order[k]);
      mesh.bone_weight(v, k) = static_cast<float>(w[order[k]] / total);
    }
  }
}

void check_option(bool ok, const char* field, double value, const char* expected) {
  if (ok) return;
  std::ostringstream s;
  s << "mesh options: " << field << " = " << value << ", expected " << expected;
  throw Error(s.str());
}

}  // namespace

void MeshBuildOptions::validate() const {
  check_option(std::isfinite(resolution) && resolution >= 0.0008 && resolution <= 0.02,
               "resolution", resolution, "0.0008 .. 0.02 m");
  check_option(std::isfinite(distance_bound) && distance_bound > 0.0 && distance_bound <= 0.005,
               "distance_bound", distance_bound, "> 0 and <= 0.005 m");
  check_option(std::isfinite(angle_bound) && angle_bound >= 5.0 && angle_bound <= 30.0,
               "angle_bound", angle_bound, "5 .. 30 degrees (the mesher terminates up to 30)");
  check_option(std::isfinite(finger_blend) && finger_blend > 0.0 && finger_blend <= 0.01,
               "finger_blend", finger_blend, "> 0 and <= 0.01 m (larger merges the fingers)");
  check_option(std::isfinite(thenar_blend) && thenar_blend > 0.0 && thenar_blend <= 0.03,
               "thenar_blend", thenar_blend, "> 0 and <= 0.03 m");
  check_option(std::isfinite(forearm_blend) && forearm_blend > 0.0 && forearm_blend <= 0.03,
               "forearm_blend", forearm_blend, "> 0 and <= 0.03 m");
  check_option(std::isfinite(palm_thickness) && palm_thickness >= 0.015 && palm_thickness <= 0.04,
               "palm_thickness", palm_thickness, "0.015 .. 0.04 m");
  check_option(std::isfinite(forearm_length) && forearm_length >= 0.01 && forearm_length <= 0.15,
               "forearm_length", forearm_length, "0.01 .. 0.15 m");
  check_option(std::isfinite(weight_falloff) && weight_falloff >= 0.0005 && weight_falloff <= 0.02,
               "weight_falloff", weight_falloff, "0.0005 .. 0.02 m");
}

double default_hand_sdf(const MeshBuildOptions& options, const Eigen::Vector3d& p) {
  options.validate();
  const HandField field(options, make_rest_skeleton(HandShape{}));
  return field(p);
}

HandModel build_default_model(const MeshBuildOptions& options, MeshBuildSummary* summary) {
  options.validate();
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  HandModel model;
  model.shape = HandShape{};
  model.skeleton = make_rest_skeleton(*model.shape);
  model.source = "default hand model";
  const HandField field(options, model.skeleton);

  mesh_surface(field, options, model.mesh);
  const auto meshed = Clock::now();
  assign_weights_and_parts(field, options, model.mesh);
  assign_triangle_parts(model.mesh);
  model.bind();

  const MeshTopologyReport topology = check_topology(model.mesh);
  if (!topology.watertight || !topology.outward_orientation || topology.degenerate_triangles > 0 ||
      topology.components != 1) {
    std::ostringstream s;
    s << "default hand mesh at resolution " << options.resolution << " m: boundary edges "
      << topology.boundary_edges << ", non-manifold edges " << topology.nonmanifold_edges
      << ", consistent orientation " << topology.consistent_orientation << ", degenerate "
      << topology.degenerate_triangles << ", components " << topology.components
      << "; expected a closed, outward-oriented 2-manifold in one piece (try a finer resolution)";
    throw Error(s.str());
  }
  if (summary) {
    summary->vertices = model.mesh.vertex_count();
    summary->triangles = model.mesh.triangle_count();
    summary->topology = topology;
    summary->mesh_seconds = std::chrono::duration<double>(meshed - start).count();
    summary->total_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  }
  return model;
}

}  // namespace handforge::render
