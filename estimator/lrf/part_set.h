#pragma once
// The skeletal parts an LRF searches for (the LTM's observable vertices after the centroid):
//   thesis16    — the thesis' 16 parts (Fig. 6.2; ICVL's labelled joints: palm P, then T1-T3 ..
//                 L1-L3 from root to tip), what Chapter 6 reports; the canonical joints ICVL does not
//                 label (four DIPs, thumb CMC) are interpolated from them for the 21-joint output
//                 (generator/formats/joint_conversion.h);
//   canonical21 — all 21 canonical joints, nothing interpolated.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "render/hand/skeleton.h"

namespace handforge::estimator {

using CanonicalXyz = std::array<Eigen::Vector3d, render::kJointCount>;

// Throws Error listing the known sets on an unknown name.
void check_part_set(const std::string& name);
std::vector<std::string> part_names(const std::string& set);
std::vector<Eigen::Vector3d> parts_from_joints(const std::string& set, const CanonicalXyz& joints);
// thesis16's slots at the centres of the bones the thesis names its parts after (Fig. 6.4: P
// proximal, I intermediate, D distal phalanx): the palm vertex stays at P, then per finger from the
// root the midpoints of its three bones (thumb: metacarpal, proximal, distal; the other fingers:
// proximal, intermediate, distal), same order as parts_from_joints("thesis16").
std::vector<Eigen::Vector3d> phalanx_centres(const CanonicalXyz& joints);
CanonicalXyz joints_from_parts(const std::string& set, const std::vector<Eigen::Vector3d>& parts);

}  // namespace handforge::estimator
