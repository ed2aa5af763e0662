#pragma once
// What a forest is grown from: depth images, and samples = (image, feature point) with optional
// labels, weights and regression targets. One structure serves every estimator:
//   holistic      — one sample per image at the hand centroid; targets = joint offsets from it;
//   patch         — many pixels per image; labels = hand part, targets = joint offsets from the pixel;
//   segmentation  — pixels of unsegmented frames; labels = hand / non-hand; weights undo the
//                   class-balanced pixel sampling.
// Regression targets are not stored per sample (2M pixels x 63 floats would not fit): each image
// holds its joints and each sample its 3-D point, and the target is their difference
// (thesis §6.3: j = ||_k (y_k - x)), computed when a node needs it.
#include <cstdint>
#include <span>
#include <vector>

#include "estimator/forest/depth_feature.h"
#include "estimator/forest/depth_image.h"

namespace handforge::estimator {

struct TrainingSample {
  uint32_t image = 0;   // index into TrainingSet::images
  FeaturePoint point;   // where features are evaluated
};

struct TrainingSet {
  std::vector<DepthCrop> images;
  std::vector<TrainingSample> samples;

  // Classification (may be empty): one label in [0, label_count) per sample.
  int label_count = 0;
  std::vector<uint16_t> labels;
  // Per-sample weights (empty = all 1): histograms and statistics count a sample this many times.
  std::vector<float> weights;

  // Regression (may be empty): per image `target_points` 3-D points (m, camera frame), stored
  // flat (image i at image_points[3 * target_points * i]); per sample the 3-D point it votes from
  // (sample_xyz[3 s]). Target of sample s = image points - sample point: 3 * target_points floats.
  int target_points = 0;
  std::vector<float> image_points;
  std::vector<float> sample_xyz;

  int target_dims() const { return 3 * target_points; }
  float weight(uint32_t s) const { return weights.empty() ? 1.0f : weights[s]; }
  // out: target_dims() floats, m.
  void target(uint32_t s, float* out) const {
    const float* y = image_points.data() + static_cast<size_t>(samples[s].image) * target_dims();
    const float* x = sample_xyz.data() + 3 * static_cast<size_t>(s);
    for (int k = 0; k < target_points; ++k) {
      out[3 * k + 0] = y[3 * k + 0] - x[0];
      out[3 * k + 1] = y[3 * k + 1] - x[1];
      out[3 * k + 2] = y[3 * k + 2] - x[2];
    }
  }
  float response(uint32_t s, const DepthFeature& f) const {
    const TrainingSample& t = samples[s];
    return feature_response(images[t.image], f, t.point);
  }

  // Capacity for `images` images and `samples` samples (labels when label_count > 0, targets when
  // target_points > 0), so that a large set is filled without the copies of vector growth.
  void reserve(size_t images, size_t samples);

  // Throws Error naming the field when sizes disagree or a label / image index is out of range.
  void validate() const;
};

}  // namespace handforge::estimator
