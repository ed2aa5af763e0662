#pragma once
// Joints between handforge's 21 canonical joints (render/hand/skeleton.h) and the label files of the
// public layouts, and between their axis conventions (docs/formats.md "Joint conversions").
//   canonical -> format: the affine tables of render/hand/joint_sets.h (icvl16, nyu36, msra21).
//   format -> canonical:
//     msra21, hands21: all 21 are canonical joints (exact);
//     nyu36:  all 21 are among the 36 points as nyu36 places them (exact for handforge's exports;
//             for real NYU labels as close as the points' placement, see joint_sets.cpp);
//     icvl16: 16 are canonical joints; the four DIPs and the thumb CMC are not labelled and are
//             interpolated (interpolate_icvl16 below).
#include <Eigen/Core>
#include <array>
#include <vector>

#include "generator/formats/public_format.h"
#include "render/hand/shape.h"
#include "render/hand/skeleton.h"

namespace handforge::generator {

using CanonicalJoints = std::array<Eigen::Vector3d, render::kJointCount>;

// The format's joints (its file order; m, camera frame) from canonical joints (m, camera frame).
std::vector<Eigen::Vector3d> format_joints(PublicFormat format, const CanonicalJoints& xyz_m);

// Canonical joints (m, camera frame) from the format's joints (m, camera frame, file order; 16, 36
// or 21 of them). For ICVL:
//   DIP of each long finger: on the segment PIP -> tip at the reference hand's ratio
//     |PIP DIP| / (|PIP DIP| + |DIP tip|) (the DIP is flexed with the PIP, so the three are close to
//     collinear; the error is the sagitta of that bend);
//   thumb CMC: where the reference hand has it in the palm frame spanned by the wrist and the index
//     and little MCPs, scaled by the frame's wrist-to-middle-MCP distance (the CMC is rigid in the
//     palm). Its offset from the palm plane depends on the hand's side, which the labels do not say:
//     `side` (ICVL's captures are right hands).
CanonicalJoints canonical_joints(PublicFormat format, const std::vector<Eigen::Vector3d>& format_xyz_m,
                                 render::Side side = render::Side::kRight);

// Canonical joints a format does not label (interpolated on import): ICVL's DIPs and thumb CMC.
std::vector<int> interpolated_joints(PublicFormat format);

// Axis conventions of the xyz label files, in mm:
//   NYU joint_xyz: x right, y up, z forward  -> (1000 x, -1000 y, 1000 z)
//   MSRA joint.txt: x right, y up, z backward -> (1000 x, -1000 y, -1000 z)
Eigen::Vector3d nyu_xyz_from_camera(const Eigen::Vector3d& xyz_m);
Eigen::Vector3d camera_from_nyu_xyz(const Eigen::Vector3d& nyu_mm);
Eigen::Vector3d msra_xyz_from_camera(const Eigen::Vector3d& xyz_m);
Eigen::Vector3d camera_from_msra_xyz(const Eigen::Vector3d& msra_mm);

}  // namespace handforge::generator
