#pragma once
// Clutter around the hand (docs/formats.md, "Clutter"): boxes, spheres and cylinders anywhere in
// the camera's view, in front of, beside or behind the hand, never touching it. The objects are
// drawn from their own stream (random.h kStreamClutter, kStreamSequenceClutter), so a config
// without clutter draws every other part of a frame exactly as before clutter existed.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "generator/sampling/placement.h"
#include "generator/sampling/random.h"
#include "generator/sampling/range.h"
#include "render/camera/camera.h"
#include "render/raycast/clutter.h"

namespace handforge::generator {

using render::ClutterObject;

struct ClutterOptions {
  double probability = 0.0;   // chance that a frame (a sequence) shows clutter, [0, 1]
  Range count{1, 3};          // objects drawn, whole numbers within [1, 16]
  // m, within [0.005, 2]: each edge of a box, the diameter of a sphere, the diameter and the
  // height of a cylinder, uniform in this range.
  Range size_m{0.04, 0.20};
  std::vector<std::string> shapes{"box", "sphere", "cylinder"};  // drawn uniformly, each once at most
  // m, within [-5, 20]: object centre depth minus the palm centre's (< 0: nearer the camera)
  Range depth_offset_m{-0.15, 0.35};
  double clearance_m = 0.01;  // m, [0, 0.5]: the gap kept to the hand, forearm and background plane
  int max_attempts = 32;      // placements tried per object before it is left out, [1, 10000]

  bool operator==(const ClutterOptions&) const = default;
  // Throws Error naming the field (clutter.<field>).
  void validate() const;
};

// Nearest camera depth (m) of any clutter point: closer than depth sensors measure.
inline constexpr double kClutterMinDepthM = 0.10;

// What clutter must respect in a frame.
struct ClutterScene {
  std::vector<Sphere> keepout;                // m, camera frame: the hand and forearm (hand_keepout.h)
  Eigen::Vector3d palm = Eigen::Vector3d::Zero();  // m, camera frame: kept in sight (palm centre)
  std::optional<double> background_depth_m;   // m, the plane the objects stay in front of
};

// Presence (probability), then the count, then each object from `rng`: a shape, its size, a
// uniform rotation, its centre at a uniform pixel of the image and at the palm depth plus
// depth_offset_m. A placement is kept when the object is at least kClutterMinDepthM deep, clear of
// every keepout sphere and of the background plane by clearance_m, and its bounding sphere stays
// off the line of sight to the palm centre; each object has max_attempts placements.
std::vector<ClutterObject> draw_clutter(const ClutterOptions& options, const render::CameraIntrinsics& camera,
                                        const ClutterScene& scene, Rng& rng);

}  // namespace handforge::generator
