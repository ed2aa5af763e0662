#pragma once
// The public "one line of u v d per frame" result format of the ICVL, NYU and MSRA benchmarks, as
// read by their shared evaluation scripts (awesome-hand-pose-estimation evaluation/src/util.py,
// used to compare published results): every line holds J joints as u v d triples (u, v pixels;
// d depth, mm), optionally preceded by the frame's file name (ICVL's test.txt). Each dataset's
// uvd is converted to xyz (mm) with that dataset's published intrinsics, exactly as util.py's
// pixel2world does:
//   x = (u - cx) d / fx,   y = (v - cy) d / fy,   z = d.
// NYU's fy is negative there (its world y points up); the sign does not change any distance.
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace handforge::estimator {

struct PublicFormat {
  std::string name;         // "icvl", "nyu", "msra"
  std::string joint_set;    // render/hand/joint_sets.h name: "icvl16", "nyu14", "msra21"
  int joints = 0;           // values per line = 3 * joints
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels, as in util.py get_param()
};

const std::vector<PublicFormat>& public_formats();
// Throws Error listing the known names on an unknown one.
const PublicFormat& public_format(std::string_view name);

// util.py pixel2world: uvd (px, px, mm) -> xyz (mm) in the dataset's world frame.
Eigen::Vector3d public_uvd_to_xyz_mm(const PublicFormat& format, const Eigen::Vector3d& uvd);
// The inverse for a handforge camera-frame point (m, y down, z > 0): the pixel u, v of the
// dataset's images and d in mm. Uses |fy| because handforge's y points down like the image rows;
// public_uvd_to_xyz_mm of the result gives the point back (NYU: with y mirrored).
Eigen::Vector3d public_xyz_m_to_uvd(const PublicFormat& format, const Eigen::Vector3d& xyz_m);

}  // namespace handforge::estimator
