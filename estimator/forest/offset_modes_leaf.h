#pragma once
// Offset-vote leaf (thesis eq. 3.5 and §3.4, after Girshick et al. 2011): for each of the
// target's 3-D points (joints), the training offsets j = y - x of the samples reaching the leaf
// are clustered with mean shift and only the densest `modes` are kept, each with a weight, so
// that a leaf casts a handful of votes instead of thousands. Patch forests only let samples
// within `vote_radius_m` of a joint vote for it (Girshick's lambda: far pixels predict a joint
// badly); the holistic forest uses an infinite radius.
//
// Payload layout (floats): for joint k in 0..J-1, for mode m in 0..M-1: x, y, z (m), weight. A
// weight of 0 marks an absent mode. weight = (weight of the leaf's voting samples within one
// bandwidth of the mode) / (weight of all samples of the leaf), so a leaf whose samples mostly lie
// far from a joint votes weakly for it.
#include <span>

#include "estimator/forest/leaf_model.h"
#include "estimator/forest/mean_shift.h"

namespace handforge::estimator {

struct OffsetModesOptions {
  MeanShiftOptions mean_shift;       // bandwidth, seeds, iterations; max_modes = M
  float vote_radius_m = 1e9f;        // only offsets shorter than this vote (m)
  int max_votes = 256;               // votes clustered per joint (reservoir-sampled above that)
  void validate() const;             // throws Error naming the field
};

class OffsetModesLeaf final : public LeafModel {
 public:
  explicit OffsetModesLeaf(OffsetModesOptions options) : options_(options) {}
  std::string name() const override { return "offset-modes"; }
  std::vector<float> fit(const TrainingSet& data, std::span<const uint32_t> samples,
                         generator::Rng& rng) const override;

 private:
  OffsetModesOptions options_;
};

// Read access to one payload: joints x modes x (x, y, z, weight).
class OffsetModesView {
 public:
  OffsetModesView(std::span<const float> payload, int joints, int modes) : data_(payload.data()), modes_(modes) {}
  const float* mode(int joint, int m) const { return data_ + (static_cast<size_t>(joint) * modes_ + m) * 4; }

 private:
  const float* data_;
  int modes_;
};

inline size_t offset_modes_payload_size(int joints, int modes) { return static_cast<size_t>(joints) * modes * 4; }

}  // namespace handforge::estimator
