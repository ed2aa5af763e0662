#include "estimator/forest/class_histogram_leaf.h"

namespace handforge::estimator {

std::vector<float> ClassHistogramLeaf::fit(const TrainingSet& data, std::span<const uint32_t> samples,
                                           generator::Rng&) const {
  std::vector<double> h(data.label_count, 0.0);
  double total = 0;
  for (uint32_t s : samples) {
    h[data.labels[s]] += data.weight(s);
    total += data.weight(s);
  }
  std::vector<float> p(data.label_count, 0.0f);
  if (total > 0)
    for (int c = 0; c < data.label_count; ++c) p[c] = static_cast<float>(h[c] / total);
  return p;
}

}  // namespace handforge::estimator
