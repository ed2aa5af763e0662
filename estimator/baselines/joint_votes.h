#pragma once
// Hough voting for the 21 joints (thesis eq. 3.5 and Algorithm 2, line 9): votes y = x + j from
// samples and trees are gathered per joint and the densest mean-shift mode is the estimate
// (Girshick et al. 2011). To bound the cost at test time only the `max_votes` heaviest votes of a
// joint enter mean shift, seeded from the heaviest few.
#include <array>
#include <vector>

#include "estimator/estimator.h"
#include "estimator/forest/mean_shift.h"

namespace handforge::estimator {

struct VoteAggregation {
  MeanShiftOptions mean_shift{0.02f, 4, 10, 1e-4f, 1};  // bandwidth (m), seeds, iterations, tolerance, modes
  int max_votes = 400;                                   // heaviest votes kept per joint
};

class JointVotes {
 public:
  void clear() {
    for (auto& v : votes_) v.clear();
  }
  void add(int joint, const Eigen::Vector3f& xyz_m, float weight) {
    if (weight > 0) votes_[joint].push_back({xyz_m, weight});
  }
  size_t count(int joint) const { return votes_[joint].size(); }
  // Densest mode per joint; confidence = the mode's support (fraction of the vote weight within one
  // bandwidth). A joint without votes is left at `fallback` with confidence 0.
  JointEstimate resolve(const VoteAggregation& options,
                        const std::array<Eigen::Vector3d, render::kJointCount>& fallback);

 private:
  std::array<std::vector<WeightedPoint>, render::kJointCount> votes_;
};

}  // namespace handforge::estimator
