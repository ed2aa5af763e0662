#include "generator/sampling/clutter_sampler.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "core/error.h"

namespace handforge::generator {

using Eigen::Vector3d;
using namespace handforge::render;

void ClutterOptions::validate() const {
  check_value("clutter.probability", probability, 0.0, 1.0);
  check_range("clutter.count", count, 1.0, 16.0);
  if (count.min != std::floor(count.min) || count.max != std::floor(count.max))
    throw Error("clutter.count = [" + std::to_string(count.min) + ", " + std::to_string(count.max) +
                "]: expected whole numbers");
  check_range("clutter.size_m", size_m, 0.005, 2.0, "m");
  if (shapes.empty()) throw Error("clutter.shapes = []: expected one or more of box, sphere, cylinder");
  for (const std::string& s : shapes)
    if (!clutter_shape_from_name(s))
      throw Error("clutter.shapes: '" + s + "': expected box, sphere or cylinder");
  if (std::set<std::string>(shapes.begin(), shapes.end()).size() != shapes.size())
    throw Error("clutter.shapes: a shape named twice, expected each at most once");
  check_range("clutter.depth_offset_m", depth_offset_m, -5.0, 20.0, "m");
  check_value("clutter.clearance_m", clearance_m, 0.0, 0.5, "m");
  if (max_attempts < 1 || max_attempts > 10000)
    throw Error("clutter.max_attempts = " + std::to_string(max_attempts) + ": expected 1 .. 10000");
}

namespace {

// Shoemake 1992: uniform on SO(3) from three uniforms (as viewpoint.cpp's uniform mode).
Eigen::Quaterniond uniform_rotation(Rng& rng) {
  const double u1 = rng.uniform01(), u2 = rng.uniform01(), u3 = rng.uniform01();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double t2 = 2.0 * std::numbers::pi * u2, t3 = 2.0 * std::numbers::pi * u3;
  return Eigen::Quaterniond(b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3)).normalized();
}

ClutterObject draw_object(const ClutterOptions& o, const CameraIntrinsics& camera, double palm_depth, Rng& rng) {
  ClutterObject c;
  c.shape = *clutter_shape_from_name(o.shapes[rng.below(o.shapes.size())]);
  auto half = [&] { return 0.5 * rng.uniform(o.size_m.min, o.size_m.max); };
  const double x = half(), y = half(), z = half();
  c.half_size = c.shape == ClutterShape::kBox      ? Vector3d(x, y, z)
                : c.shape == ClutterShape::kSphere ? Vector3d(x, x, x)
                                                   : Vector3d(x, x, z);
  c.rotation = uniform_rotation(rng);
  const double u = rng.uniform(0.0, camera.width), v = rng.uniform(0.0, camera.height);
  c.centre = camera.unproject(u, v, palm_depth + rng.uniform(o.depth_offset_m.min, o.depth_offset_m.max));
  return c;
}

// Distance (m) from p to the segment from the camera centre to `end`.
double distance_to_sight_line(const Vector3d& p, const Vector3d& end) {
  const double t = std::clamp(p.dot(end) / end.squaredNorm(), 0.0, 1.0);
  return (p - t * end).norm();
}

bool fits(const ClutterObject& c, const ClutterOptions& o, const ClutterScene& scene) {
  const double r = bounding_radius(c);
  if (c.centre.z() - r < kClutterMinDepthM) return false;
  if (scene.background_depth_m && c.centre.z() + r + o.clearance_m > *scene.background_depth_m) return false;
  if (distance_to_sight_line(c.centre, scene.palm) <= r) return false;
  for (const Sphere& s : scene.keepout) {
    const double need = s.radius + o.clearance_m;
    if ((c.centre - s.centre).norm() - r >= need) continue;  // clear of the bounding sphere already
    if (signed_distance(c, s.centre) < need) return false;
  }
  return true;
}

}  // namespace

std::vector<ClutterObject> draw_clutter(const ClutterOptions& o, const CameraIntrinsics& camera,
                                        const ClutterScene& scene, Rng& rng) {
  std::vector<ClutterObject> objects;
  if (!rng.bernoulli(o.probability)) return objects;
  const auto lo = static_cast<uint64_t>(o.count.min), hi = static_cast<uint64_t>(o.count.max);
  const uint64_t count = lo + rng.below(hi - lo + 1);
  for (uint64_t k = 0; k < count; ++k)
    for (int attempt = 0; attempt < o.max_attempts; ++attempt) {
      const ClutterObject c = draw_object(o, camera, scene.palm.z(), rng);
      if (!fits(c, o, scene)) continue;
      objects.push_back(c);
      break;
    }
  return objects;
}

}  // namespace handforge::generator
