#pragma once
// Leaf models as plug-ins (thesis §3.4 "predictor L"): what a leaf stores about the training
// samples that reached it, as one block of floats in the tree's payload table (tree.h). Each
// model defines its layout and ships the reader for it next to fit(), so a model file needs no
// per-model node type. Models in this folder:
//   ClassHistogramLeaf (class_histogram_leaf.h) — p(c | leaf), averaged over trees by eq. 3.2;
//   OffsetModesLeaf    (offset_modes_leaf.h)    — per joint the top mean-shift modes of the 3-D
//                                                offset votes (eq. 3.5, Girshick et al. 2011);
//   gaussian_mixture_leaf.h — the payload interface HSF leaves (thesis §7.6.4-7.6.5,
//                                                Algorithm 10) plug into: a GMM over pose
//                                                parameters, one component per offset cluster.
#include <span>
#include <string>
#include <vector>

#include "estimator/forest/training_set.h"
#include "generator/sampling/random.h"

namespace handforge::estimator {

class LeafModel {
 public:
  virtual ~LeafModel() = default;
  virtual std::string name() const = 0;
  // Payload of one leaf from the samples reaching it (non-empty); rng: the leaf's own stream.
  // Must be a pure function of (data, samples, rng) so that training is deterministic.
  virtual std::vector<float> fit(const TrainingSet& data, std::span<const uint32_t> samples,
                                 generator::Rng& rng) const = 0;
};

}  // namespace handforge::estimator
