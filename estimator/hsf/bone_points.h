#pragma once
// Points inside the bones a kinematic node's sample places (kinematic_nodes.h), for scoring the
// silver energy's terms (eq. 7.5-7.6) along the bones and not only at the joints (eq. 7.4): a
// finger sample whose joints lie inside the silhouette but whose bone crosses the background
// between two fingers, or floats in front of the surface, then costs what it should.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "estimator/hsf/kinematic_nodes.h"

namespace handforge::estimator {

// Replaces `out` with `per_bone` evenly spaced points strictly inside each bone of node `k`:
// from its input joint x to each of its outputs y_l (the wrist to the five finger roots, a finger's
// root to its next joint), and, for layer 4, from its first output to its second (a finger's last
// bone). Layer 1's input is the hand centroid, not a joint: no bones. children: y_l in k.outputs'
// order.
void bone_points(const KinematicNode& k, const Eigen::Vector3d& x, std::span<const Eigen::Vector3d> children,
                 int per_bone, std::vector<Eigen::Vector3d>& out);

}  // namespace handforge::estimator
