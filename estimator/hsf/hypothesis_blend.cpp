#include "estimator/hsf/hypothesis_blend.h"

#include <algorithm>
#include <cmath>

namespace handforge::estimator {

std::array<Eigen::Vector3d, render::kJointCount> blended_joints(std::span<const ScoredHypothesis> scored, double blend,
                                                                const render::RestSkeleton& skeleton) {
  const double best = std::min_element(scored.begin(), scored.end(), [](const auto& a, const auto& b) {
                        return a.energy < b.energy;
                      })->energy;
  const double scale = blend * best;
  std::array<Eigen::Vector3d, render::kJointCount> sum;
  for (Eigen::Vector3d& s : sum) s.setZero();
  double total = 0;
  for (const ScoredHypothesis& h : scored) {
    const double excess = h.energy - best;
    const double w = excess <= 0 ? 1.0 : scale > 0 ? std::exp(-excess / scale) : 0.0;
    if (w < 1e-9) continue;
    const render::PosedSkeleton posed = render::forward_kinematics(skeleton, h.pose);
    for (int j = 0; j < render::kJointCount; ++j) sum[j] += w * posed.joints[j];
    total += w;
  }
  for (Eigen::Vector3d& s : sum) s /= total;
  return sum;
}

}  // namespace handforge::estimator
