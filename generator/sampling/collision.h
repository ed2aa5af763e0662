#pragma once
// Self-intersection test of a posed hand (docs/design.md §6: fingers passing through each other or
// the palm), on a capsule model of the skeleton.
//
// Model (right-hand wrist frame; a left hand is tested as its mirror image, which has the same
// distances):
//  - 15 finger capsules, one per phalanx (thumb metacarpal, proximal, distal; long fingers
//    proximal, middle, distal), tapered between the joint radii RestSkeleton::radius of their two
//    joints times `radius_scale`; the distal capsule ends one tip radius short of the tip joint, as
//    in the default mesh, so that the tip lies on the skin.
//  - The palm core: a slab of half-thickness `palm_half_thickness_m` (scaled with the hand width)
//    about z = -3 mm (the palm's centre plane in the default mesh) over a convex outline in the
//    wrist frame: from beside the wrist (y = 0) under the index and little MCPs up to each long
//    finger's MCP moved one MCP radius towards the wrist (so a proximal phalanx flexed by 90 deg
//    just touches it).
// A pose collides when two capsules of different fingers interpenetrate by more than
// `tolerance_m` (`thumb_tolerance_m` when one is the thumb's), or a capsule of a finger (not the
// thumb metacarpal, which lies in the thenar eminence) penetrates the palm core by more than
// `tolerance_m`. Capsules of one finger are never
// tested against each other (they share joints). Flesh is soft and neighbouring fingers touch at
// rest, so the radii are scaled down and a small overlap is tolerated. The thumb gets more: it folds
// over and presses onto the curled fingers (the named fist posture puts its proximal phalanx 4-11 mm
// into the middle finger's capsules, depending on the hand's proportions), while a thumb passing
// through a finger (axes within a few mm, depth ~ the radii sum of 15 mm) is still caught. Within
// the joint limits the long fingers cannot reach the palm core (MCP 90, PIP 110, DIP 60 leaves the
// tip ~1 mm short); the palm test catches poses beyond the limits and imported rigs' proportions.
#include <string>

#include "render/hand/kinematics.h"
#include "render/hand/pose.h"

namespace handforge::generator {

struct CollisionOptions {
  double tolerance_m = 0.002;            // m, interpenetration allowed (soft tissue)
  double thumb_tolerance_m = 0.012;      // m, the same for pairs with a thumb capsule
  double radius_scale = 0.85;            // capsule radius / flesh radius, (0, 1]
  double palm_half_thickness_m = 0.011;  // m at the reference width, half the palm core's depth
  bool check_palm = true;                // test fingers against the palm core

  bool operator==(const CollisionOptions&) const = default;
  // Throws Error naming the field: tolerances in [0, 0.02] m, radius_scale in (0, 1],
  // palm_half_thickness in [0, 0.03] m.
  void validate() const;
};

struct Contact {
  double depth_m = 0.0;  // interpenetration (> tolerance when colliding), m
  std::string what;      // e.g. "index proximal x middle middle", "thumb distal x palm"
};

// Deepest intersection beyond the tolerance of `pose`'s articulation (its global transform is
// ignored); false when the pose is collision-free. `contact` (optional) describes it.
bool self_intersects(const render::RestSkeleton& skeleton, const render::HandPose& pose,
                     const CollisionOptions& options = {}, Contact* contact = nullptr);

}  // namespace handforge::generator
