#pragma once
// The optional forearm of a rendered hand (docs/design.md §6: optional forearm, attached to the wrist, of
// random length and angle). The default mesh ends in a 5 cm forearm stub (label 17) that always follows the
// wrist; a forearm adds a capsule (label 17, RayCaster role kForearm) along forearm_direction() in
// the hand's frame, from 3 cm below the wrist (inside the stub) to `length_m`, of radius
// 0.25 x hand width (the stub's mean half-thickness). Lengths under 3 cm show the stub only.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "render/hand/hand_mesh.h"
#include "render/hand/shape.h"

namespace handforge::render {

struct ForearmParams {
  double length_m = 0.0;       // m, from the wrist joint
  double flexion_deg = 0.0;    // deg, > 0: hand bent towards the palm side
  double deviation_deg = 0.0;  // deg, > 0: radial, towards the thumb
  bool operator==(const ForearmParams&) const = default;
  // Throws Error naming the field (forearm.<field>): length in [0, 0.5] m, flexion in [-80, 80] deg,
  // deviation in [-40, 40] deg (the anatomical range with margin).
  void validate() const;
};

inline constexpr double kForearmStartM = 0.03;          // m below the wrist, inside the mesh's stub
inline constexpr double kForearmRadiusPerHandWidth = 0.25;

// Unit direction of the forearm axis from the wrist, in the model frame of `side` (fingers -y, palm
// facing -z, thumb +x for a right hand, mirrored for a left one): +y turned towards the palm side
// (-z) by the flexion and towards the thumb by the deviation, since a hand bent palmwards / radially
// relative to the forearm sees its forearm tilted that way:
//   right hand: (cos f sin d, cos f cos d, -sin f).
Eigen::Vector3d forearm_direction(const ForearmParams& params, Side side);

// The capsule mesh (m, camera frame) of a forearm at a posed wrist: `wrist` is the wrist joint,
// `rotation` the hand's global rotation (HandPose::rotation). Empty when length_m <= kForearmStartM.
void forearm_mesh(const ForearmParams& params, Side side, double hand_width_m,
                  const Eigen::Vector3d& wrist, const Eigen::Quaterniond& rotation, VerticesF& vertices,
                  TrianglesI& triangles);

}  // namespace handforge::render
