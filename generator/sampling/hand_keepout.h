#pragma once
// The volume clutter keeps out of (docs/formats.md, "Clutter"): spheres that together contain the
// posed hand's flesh and its forearm, so an object clear of every sphere cannot touch the hand mesh
// and every hand label stays the hand's own.
#include <optional>
#include <vector>

#include "generator/sampling/placement.h"
#include "generator/sampling/sequence.h"
#include "render/hand/kinematics.h"
#include "render/hand/pose.h"
#include "render/raycast/forearm.h"

namespace handforge::generator {

// Conservative radius (m) of the forearm around its axis: the capsule's is 0.25 x hand width
// (< 2.5 cm), the default mesh's 5 cm stub is under 3.5 cm thick.
inline constexpr double kForearmBoundRadiusM = 0.04;
// Length (m) of the default mesh's forearm stub, which follows the wrist without a forearm.
inline constexpr double kForearmStubM = 0.05;

// Spheres (m, camera frame) containing a posed hand: each bone sampled at most 5 mm apart with the
// larger of its joint radii, the palm as a 6 x 6 grid over its outline (hand_spheres' four palm
// corners), and the forearm axis (forearm_direction, at least the stub's length) with
// kForearmBoundRadiusM; each sphere is grown by half its spacing, so the union holds the capsules
// between the samples.
std::vector<Sphere> hand_keepout(const render::RestSkeleton& skeleton, const render::PosedSkeleton& posed,
                                 const render::HandPose& pose, render::Side side,
                                 const std::optional<render::ForearmParams>& forearm);

// One sphere containing every place the hand of a sequence can reach: the palm centre's position
// box, the hand radius around it, and the forearm (or stub) with kForearmBoundRadiusM.
Sphere sequence_keepout(const PositionBox& box, const std::optional<render::ForearmParams>& forearm);

}  // namespace handforge::generator
