#include "render/raycast/clutter.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "render/raycast/primitive_meshes.h"

namespace handforge::render {

namespace {

constexpr int kSphereSubdivisions = 3;  // 1 280 triangles: smooth at hand distances (~1 px facets)
constexpr int kCylinderSegments = 32;

[[noreturn]] void invalid(const char* field, const Eigen::Vector3d& v, const char* expected) {
  std::ostringstream s;
  s << "clutter." << field << " = [" << v.x() << ", " << v.y() << ", " << v.z() << "]: expected " << expected;
  throw Error(s.str());
}

// The object's frame: p relative to the centre, in the object's axes.
Eigen::Vector3d to_object(const ClutterObject& o, const Eigen::Vector3d& p) {
  return o.rotation.conjugate() * (p - o.centre);
}

}  // namespace

const char* clutter_shape_name(ClutterShape shape) {
  switch (shape) {
    case ClutterShape::kBox: return "box";
    case ClutterShape::kSphere: return "sphere";
    case ClutterShape::kCylinder: return "cylinder";
  }
  return "?";
}

std::optional<ClutterShape> clutter_shape_from_name(const std::string& name) {
  for (ClutterShape s : {ClutterShape::kBox, ClutterShape::kSphere, ClutterShape::kCylinder})
    if (name == clutter_shape_name(s)) return s;
  return std::nullopt;
}

bool ClutterObject::operator==(const ClutterObject& o) const {
  return shape == o.shape && centre == o.centre && rotation.coeffs() == o.rotation.coeffs() &&
         half_size == o.half_size;
}

void ClutterObject::validate() const {
  if (!centre.allFinite()) invalid("centre", centre, "finite coordinates in m");
  if (!half_size.allFinite() || !(half_size.minCoeff() > 0.0)) invalid("half_size", half_size, "> 0 m");
  if (!rotation.coeffs().allFinite() || std::abs(rotation.norm() - 1.0) > 1e-6)
    invalid("rotation", rotation.vec(), "a unit quaternion");
  const Eigen::Vector3d& h = half_size;
  if (shape == ClutterShape::kSphere && !(h.x() == h.y() && h.y() == h.z()))
    invalid("half_size", h, "three equal radii for a sphere");
  if (shape == ClutterShape::kCylinder && h.x() != h.y())
    invalid("half_size", h, "equal x and y (the radius) for a cylinder");
}

double bounding_radius(const ClutterObject& o) {
  switch (o.shape) {
    case ClutterShape::kBox: return o.half_size.norm();
    case ClutterShape::kSphere: return o.half_size.x();
    case ClutterShape::kCylinder: return std::hypot(o.half_size.x(), o.half_size.z());
  }
  return o.half_size.norm();
}

double signed_distance(const ClutterObject& o, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = to_object(o, p);
  switch (o.shape) {
    case ClutterShape::kSphere: return q.norm() - o.half_size.x();
    case ClutterShape::kBox: {
      const Eigen::Vector3d d = q.cwiseAbs() - o.half_size;
      return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    }
    case ClutterShape::kCylinder: {
      const Eigen::Vector2d d(std::hypot(q.x(), q.y()) - o.half_size.x(), std::abs(q.z()) - o.half_size.z());
      return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    }
  }
  return q.norm();
}

void clutter_mesh(std::span<const ClutterObject> objects, VerticesF& vertices, TrianglesI& triangles) {
  vertices.resize(0, 3);
  triangles.resize(0, 3);
  for (const ClutterObject& o : objects) {
    o.validate();
    const Eigen::Vector3f c = o.centre.cast<float>();
    const Eigen::Matrix3f r = o.rotation.toRotationMatrix().cast<float>();
    const Eigen::Vector3f h = o.half_size.cast<float>();
    switch (o.shape) {
      case ClutterShape::kBox: append_box(c, r, h, vertices, triangles); break;
      case ClutterShape::kCylinder: append_cylinder(c, r, h.x(), h.z(), kCylinderSegments, vertices, triangles); break;
      case ClutterShape::kSphere: {
        VerticesF sv;
        TrianglesI st;
        make_icosphere(c, h.x(), kSphereSubdivisions, sv, st);
        const auto first = static_cast<int>(vertices.rows());
        vertices.conservativeResize(first + sv.rows(), 3);
        vertices.bottomRows(sv.rows()) = sv;
        triangles.conservativeResize(triangles.rows() + st.rows(), 3);
        triangles.bottomRows(st.rows()) = st.array() + first;
        break;
      }
    }
  }
}

}  // namespace handforge::render
