#pragma once
// Scene placement (docs/design.md §6: distance and image-position ranges, the hand always inside the image):
// where the rotated hand goes in front of the camera.
//
// The palm centre (the NYU "C" point: 0.5 wrist + 0.125 x each long-finger MCP) is put at a pixel
// (u, v) = (u_fraction * width, v_fraction * height) and depth z (camera z, m), each uniform in
// its range. The hand counts as inside when every bounding sphere (hand_spheres) projects inside
// the image with `margin_px` to spare; otherwise the position is re-drawn from the next sub-stream.
// The forearm is not required to be inside (it leaves the image through an edge, as in real data).
#include <array>
#include <cstdint>

#include "generator/sampling/random.h"
#include "generator/sampling/range.h"
#include "render/camera/camera.h"
#include "render/hand/kinematics.h"

namespace handforge::generator {

struct PlacementOptions {
  Range distance_m{0.25, 0.55};  // m, depth of the palm centre
  Range u_fraction{0.3, 0.7};    // palm centre column / image width, within [0, 1]
  Range v_fraction{0.3, 0.7};    // palm centre row / image height, within [0, 1]
  double margin_px = 2.0;        // pixels kept free between the hand and the image border
  int max_attempts = 64;         // positions tried before the fallback (range centre, far end)

  bool operator==(const PlacementOptions&) const = default;
  // Throws Error naming the field (placement.<field>): distance within [0.05, 20] m, fractions
  // within [0, 1], margin in [0, 1000] px, max_attempts in [1, 100000].
  void validate() const;
};

struct Sphere {
  Eigen::Vector3d centre;  // m
  double radius;           // m
};
inline constexpr int kHandSphereCount = render::kJointCount + 4;
// Spheres containing the hand's flesh (without the forearm): the 21 joint spheres
// (RestSkeleton::radius) and 4 for the palm's corners beside the wrist and the outer MCPs.
std::array<Sphere, kHandSphereCount> hand_spheres(const render::RestSkeleton& skeleton,
                                                  const render::PosedSkeleton& posed);
// Palm centre of a posed skeleton, same frame as posed.joints.
Eigen::Vector3d palm_centre(const render::PosedSkeleton& posed);
// True when every sphere lies in front of the camera (z > radius + 1 cm) and projects inside the
// image shrunk by margin_px (conservatively: the projection of each sphere's bounding cube).
bool inside_image(const render::CameraIntrinsics& camera,
                  const std::array<Sphere, kHandSphereCount>& spheres, double margin_px,
                  const Eigen::Vector3d& offset = Eigen::Vector3d::Zero());

struct Placement {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // m, the pose's wrist translation
  double u = 0.0, v = 0.0;                                // pixels, of the palm centre
  double depth_m = 0.0;                                   // m, camera z of the palm centre
};

// Places `pose` (its rotation set, translation ignored) for frame `index`: attempt k draws (u, v,
// z) from stream_seed(run_seed, index, stream, k). After max_attempts misses it tries the centre of
// the u / v ranges at the far end of the distance range; if even that does not fit, throws Error
// naming the options to change.
Placement place_hand(const PlacementOptions& options, const render::CameraIntrinsics& camera,
                     const render::RestSkeleton& skeleton, const render::HandPose& pose,
                     uint64_t run_seed, uint64_t index, uint64_t stream = kStreamPlacement);

}  // namespace handforge::generator
