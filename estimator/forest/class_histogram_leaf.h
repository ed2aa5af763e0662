#pragma once
// Class histogram leaf (thesis eq. 3.2): the normalised, weighted label histogram p_t(c | x) of
// the samples reaching the leaf; the forest's estimate is the mean over trees,
// L(c | x) = 1/T sum_t p_t(c | x). Payload: label_count floats summing to 1.
#include "estimator/forest/leaf_model.h"

namespace handforge::estimator {

class ClassHistogramLeaf final : public LeafModel {
 public:
  std::string name() const override { return "class-histogram"; }
  std::vector<float> fit(const TrainingSet& data, std::span<const uint32_t> samples,
                         generator::Rng& rng) const override;
};

}  // namespace handforge::estimator
