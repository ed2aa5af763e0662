#include "estimator/baselines/joint_votes.h"

#include <algorithm>

namespace handforge::estimator {

JointEstimate JointVotes::resolve(const VoteAggregation& o,
                                  const std::array<Eigen::Vector3d, render::kJointCount>& fallback) {
  JointEstimate e;
  e.found = true;
  for (int k = 0; k < render::kJointCount; ++k) {
    std::vector<WeightedPoint>& v = votes_[k];
    e.xyz_m[k] = fallback[k];
    e.confidence[k] = 0.0;
    if (v.empty()) continue;
    if (static_cast<int>(v.size()) > o.max_votes) {
      // Heaviest votes; ties in weight broken by position in the list (deterministic).
      std::nth_element(v.begin(), v.begin() + o.max_votes, v.end(),
                       [](const WeightedPoint& a, const WeightedPoint& b) { return a.weight > b.weight; });
      v.resize(o.max_votes);
    }
    MeanShiftOptions ms = o.mean_shift;
    ms.max_modes = 1;
    const std::vector<Mode> modes = mean_shift_modes(v, ms);
    if (modes.empty()) continue;
    e.xyz_m[k] = modes.front().xyz.cast<double>();
    e.confidence[k] = modes.front().support;
  }
  return e;
}

}  // namespace handforge::estimator
