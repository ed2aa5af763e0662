#include "estimator/hsf/bone_points.h"

namespace handforge::estimator {

void bone_points(const KinematicNode& k, const Eigen::Vector3d& x, std::span<const Eigen::Vector3d> children,
                 int per_bone, std::vector<Eigen::Vector3d>& out) {
  out.clear();
  if (k.layer == 1) return;
  for (size_t i = 0; i < children.size(); ++i) {
    const Eigen::Vector3d& from = (k.layer == 4 && i > 0) ? children[i - 1] : x;
    for (int p = 1; p <= per_bone; ++p)
      out.push_back(from + (children[i] - from) * (static_cast<double>(p) / (per_bone + 1)));
  }
}

}  // namespace handforge::estimator
