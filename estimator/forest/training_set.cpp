#include "estimator/forest/training_set.h"

#include <string>

#include "core/error.h"

namespace handforge::estimator {

void TrainingSet::reserve(size_t image_count, size_t sample_count) {
  images.reserve(image_count);
  samples.reserve(sample_count);
  if (label_count > 0) labels.reserve(sample_count);
  if (target_points > 0) {
    image_points.reserve(image_count * static_cast<size_t>(target_dims()));
    sample_xyz.reserve(3 * sample_count);
  }
}

void TrainingSet::validate() const {
  const size_t n = samples.size();
  if (n == 0) throw Error("training set: no samples");
  for (size_t s = 0; s < n; ++s)
    if (samples[s].image >= images.size())
      throw Error("training set: sample " + std::to_string(s) + " names image " + std::to_string(samples[s].image) +
                  " of " + std::to_string(images.size()));
  if (!labels.empty()) {
    if (labels.size() != n)
      throw Error("training set: " + std::to_string(labels.size()) + " labels for " + std::to_string(n) + " samples");
    if (label_count < 1) throw Error("training set: label_count " + std::to_string(label_count) + ", expected >= 1");
    for (size_t s = 0; s < n; ++s)
      if (labels[s] >= label_count)
        throw Error("training set: sample " + std::to_string(s) + " label " + std::to_string(labels[s]) +
                    ", expected < " + std::to_string(label_count));
  }
  if (!weights.empty() && weights.size() != n)
    throw Error("training set: " + std::to_string(weights.size()) + " weights for " + std::to_string(n) + " samples");
  if (target_points > 0) {
    if (image_points.size() != images.size() * static_cast<size_t>(target_dims()))
      throw Error("training set: image_points holds " + std::to_string(image_points.size()) + " floats, expected " +
                  std::to_string(images.size() * target_dims()));
    if (sample_xyz.size() != 3 * n)
      throw Error("training set: sample_xyz holds " + std::to_string(sample_xyz.size()) + " floats, expected " +
                  std::to_string(3 * n));
  }
}

}  // namespace handforge::estimator
