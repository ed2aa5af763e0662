#include "estimator/eval/public_format.h"

#include <cmath>

#include "core/error.h"

namespace handforge::estimator {

const std::vector<PublicFormat>& public_formats() {
  // Intrinsics of util.py get_param(); joint counts of the published result files
  // (ICVL 16, NYU 14 of 36, MSRA 21).
  static const std::vector<PublicFormat> formats = {
      {"icvl", "icvl16", 16, 240.99, 240.96, 160.0, 120.0},
      {"nyu", "nyu14", 14, 588.03, -587.07, 320.0, 240.0},
      {"msra", "msra21", 21, 241.42, 241.42, 160.0, 120.0},
  };
  return formats;
}

const PublicFormat& public_format(std::string_view name) {
  std::string known;
  for (const PublicFormat& f : public_formats()) {
    if (f.name == name) return f;
    known += (known.empty() ? "" : ", ") + f.name;
  }
  throw Error("--format '" + std::string(name) + "': unknown, expected one of " + known);
}

Eigen::Vector3d public_uvd_to_xyz_mm(const PublicFormat& f, const Eigen::Vector3d& uvd) {
  const double d = uvd.z();
  return {(uvd.x() - f.cx) * d / f.fx, (uvd.y() - f.cy) * d / f.fy, d};
}

Eigen::Vector3d public_xyz_m_to_uvd(const PublicFormat& f, const Eigen::Vector3d& xyz_m) {
  const Eigen::Vector3d mm = xyz_m * 1000.0;
  if (!(mm.z() > 0.0)) return Eigen::Vector3d::Zero();  // behind the camera: no pixel; scored as far off
  return {mm.x() * f.fx / mm.z() + f.cx, mm.y() * std::abs(f.fy) / mm.z() + f.cy, mm.z()};
}

}  // namespace handforge::estimator
