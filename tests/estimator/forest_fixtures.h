#pragma once
// Small synthetic training problems for the forest core tests: 40 x 40 depth images at 1 m with a
// nearer square or a step edge, one sample per image at the centre, 100 px per metre (so a probe
// offset of 0.1 m is 10 px).
#include <opencv2/core.hpp>

#include "estimator/forest/training_set.h"
#include "generator/sampling/random.h"

namespace handforge::estimator::testing {

inline constexpr int kSize = 40;

inline TrainingSample centre_sample(uint32_t image) {
  return {image, FeaturePoint{20.0f, 20.0f, 100.0f, 100.0f}};
}

// Label 1: a 6x6 square at 0.8 m right of the centre (u 26..31); label 0: the same on the left
// (u 8..13). Rows random.
inline TrainingSet left_right_squares(int count, uint64_t seed) {
  generator::Rng rng(seed);
  TrainingSet data;
  data.label_count = 2;
  for (int i = 0; i < count; ++i) {
    cv::Mat1f d(kSize, kSize, 1.0f);
    const int label = static_cast<int>(rng.below(2));
    const int v = 5 + static_cast<int>(rng.below(24));
    d(cv::Rect(label ? 26 : 8, v, 6, 6)) = 0.8f;
    data.images.push_back(DepthCrop::from_depth(d));
    data.samples.push_back(centre_sample(i));
    data.labels.push_back(static_cast<uint16_t>(label));
  }
  return data;
}

// Depth 1 m left of column `edge`, missing (background) from it on; target: the edge's x offset
// from the centre in metres ((edge - 20) / 100) as one 3-D target point.
inline cv::Mat1f step_image(int edge) {
  cv::Mat1f d(kSize, kSize, 0.0f);
  d(cv::Rect(0, 0, edge, kSize)) = 1.0f;
  return d;
}

inline TrainingSet step_edges(int count, uint64_t seed) {
  generator::Rng rng(seed);
  TrainingSet data;
  data.target_points = 1;
  for (int i = 0; i < count; ++i) {
    const int edge = 8 + static_cast<int>(rng.below(25));  // 8..32
    data.images.push_back(DepthCrop::from_depth(step_image(edge)));
    data.samples.push_back(centre_sample(i));
    data.image_points.insert(data.image_points.end(), {(edge - 20) / 100.0f, 0.0f, 0.0f});
    data.sample_xyz.insert(data.sample_xyz.end(), {0.0f, 0.0f, 0.0f});
  }
  return data;
}

}  // namespace handforge::estimator::testing
