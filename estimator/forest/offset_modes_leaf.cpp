#include "estimator/forest/offset_modes_leaf.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "estimator/forest/reservoir.h"

namespace handforge::estimator {

void OffsetModesOptions::validate() const {
  if (!(mean_shift.bandwidth_m > 0) || !std::isfinite(mean_shift.bandwidth_m))
    throw Error("bandwidth " + std::to_string(mean_shift.bandwidth_m) + " m, expected a finite value > 0");
  if (mean_shift.max_modes < 1 || mean_shift.max_modes > 16)
    throw Error("modes per joint " + std::to_string(mean_shift.max_modes) + ", expected 1..16");
  if (mean_shift.max_seeds < 1) throw Error("mean-shift seeds " + std::to_string(mean_shift.max_seeds) + ", expected >= 1");
  if (mean_shift.max_iterations < 1)
    throw Error("mean-shift iterations " + std::to_string(mean_shift.max_iterations) + ", expected >= 1");
  if (!(vote_radius_m > 0)) throw Error("vote radius " + std::to_string(vote_radius_m) + " m, expected > 0");
  if (max_votes < 1) throw Error("votes per joint " + std::to_string(max_votes) + ", expected >= 1");
}

std::vector<float> OffsetModesLeaf::fit(const TrainingSet& data, std::span<const uint32_t> samples,
                                        generator::Rng& rng) const {
  const int joints = data.target_points, modes = options_.mean_shift.max_modes;
  std::vector<float> payload(offset_modes_payload_size(joints, modes), 0.0f);
  double leaf_weight = 0;
  for (uint32_t s : samples) leaf_weight += data.weight(s);
  if (!(leaf_weight > 0)) return payload;

  std::vector<float> target(data.target_dims());
  const float r2 = options_.vote_radius_m * options_.vote_radius_m;
  for (int k = 0; k < joints; ++k) {
    Reservoir<WeightedPoint> votes(options_.max_votes, rng);
    double voting_weight = 0;
    for (uint32_t s : samples) {
      data.target(s, target.data());
      const Eigen::Vector3f j(target[3 * k], target[3 * k + 1], target[3 * k + 2]);
      if (j.squaredNorm() > r2) continue;
      votes.add({j, data.weight(s)});
      voting_weight += data.weight(s);
    }
    if (votes.items().empty()) continue;
    const std::vector<Mode> found = mean_shift_modes(votes.items(), options_.mean_shift);
    // support is relative to the clustered votes; scale it to the whole leaf.
    const double scale = voting_weight / leaf_weight;
    for (size_t m = 0; m < found.size(); ++m) {
      float* dst = payload.data() + (static_cast<size_t>(k) * modes + m) * 4;
      dst[0] = found[m].xyz.x();
      dst[1] = found[m].xyz.y();
      dst[2] = found[m].xyz.z();
      dst[3] = static_cast<float>(found[m].support * scale);
    }
  }
  return payload;
}

}  // namespace handforge::estimator
