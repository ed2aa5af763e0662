#pragma once
// Several leaf models in one payload, one after the other (e.g. the patch forest's part histogram
// followed by its offset modes): a leaf model plug-in made of plug-ins. Payload: the parts'
// payloads concatenated in order; each part's size must be fixed for a given training set, so a
// reader can find part k at the sum of the sizes before it.
#include <vector>

#include "estimator/forest/leaf_model.h"

namespace handforge::estimator {

class ConcatenatedLeaf final : public LeafModel {
 public:
  // parts must outlive this object.
  explicit ConcatenatedLeaf(std::vector<const LeafModel*> parts) : parts_(std::move(parts)) {}
  std::string name() const override {
    std::string n;
    for (const LeafModel* p : parts_) n += (n.empty() ? "" : "+") + p->name();
    return n;
  }
  std::vector<float> fit(const TrainingSet& data, std::span<const uint32_t> samples,
                         generator::Rng& rng) const override {
    std::vector<float> out;
    for (const LeafModel* p : parts_) {
      const std::vector<float> part = p->fit(data, samples, rng);
      out.insert(out.end(), part.begin(), part.end());
    }
    return out;
  }

 private:
  std::vector<const LeafModel*> parts_;
};

}  // namespace handforge::estimator
