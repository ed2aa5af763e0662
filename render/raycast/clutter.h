#pragma once
// Clutter: simple objects near the hand, as real captures show them (a mug, a box, a shoulder;
// docs/formats.md, "Clutter"). Each object is a box, a sphere or a cylinder placed in the camera
// frame; RayCaster role kClutter, label kLabelSceneObject (18) like the background plane: not a
// hand part, so mask 0. The generator places them clear of the hand (generator/sampling/
// clutter_sampler.h); here are their geometry, their exact distance function and their meshes.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "render/hand/hand_mesh.h"

namespace handforge::render {

enum class ClutterShape : uint8_t { kBox, kSphere, kCylinder };

// "box", "sphere", "cylinder".
const char* clutter_shape_name(ClutterShape shape);
// The shape of that name; nullopt for any other.
std::optional<ClutterShape> clutter_shape_from_name(const std::string& name);

struct ClutterObject {
  ClutterShape shape = ClutterShape::kBox;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();                 // m, camera frame
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();     // unit, object -> camera frame
  // m, in the object frame: a box's half edges; a sphere's radius (all three); a cylinder's radius
  // (x, y) and half height (z, its axis).
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();

  bool operator==(const ClutterObject& other) const;
  // Throws Error naming the field (clutter.<field>): finite centre, half sizes > 0 m, a unit
  // rotation; a sphere's three and a cylinder's first two half sizes equal.
  void validate() const;
};

// Radius (m) of the smallest sphere about `centre` that contains the object.
double bounding_radius(const ClutterObject& object);
// Exact signed distance (m) from p (camera frame, m) to the object's surface: < 0 inside.
double signed_distance(const ClutterObject& object, const Eigen::Vector3d& p);

// Triangle meshes of the objects (m, camera frame), appended in order into one vertex and triangle
// set (cleared first). Every vertex lies on the object's surface and every triangle inside the
// solid: a sphere is an icosphere of 1 280 triangles, a cylinder has 32 sides.
void clutter_mesh(std::span<const ClutterObject> objects, VerticesF& vertices, TrianglesI& triangles);

}  // namespace handforge::render
