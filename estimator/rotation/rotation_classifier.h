#pragma once
// The global rotation classifier of thesis §7.7.2 (Sharp et al. 2015 use random ferns; here a
// classification forest, as the segmentation forest's): class-histogram leaves over the K rotation
// clusters (rotation_clusters.h), information gain (eq. 3.1), eq. 3.12 features read at the hand's
// centroid and normalised by its depth (eq. 6.3), as the holistic forest reads them. Its posterior
// (eq. 3.2, the trees' mean histogram) says which clusters' HSF to search.
#include <vector>

#include <opencv2/core.hpp>

#include "estimator/forest/forest.h"
#include "estimator/forest/forest_trainer.h"
#include "estimator/forest/training_set.h"
#include "estimator/hand_centroid.h"
#include "render/camera/camera.h"

namespace handforge::estimator {

class RotationClassifier {
 public:
  // Throws Error unless every leaf holds `clusters` probabilities.
  RotationClassifier(Forest forest, int clusters);
  // p(cluster | frame), `clusters()` values summing to 1; depth_m: the segmented hand.
  std::vector<double> posterior(const cv::Mat1f& depth_m, const HandCentroid& centroid,
                                const render::CameraIntrinsics& camera) const;
  int clusters() const { return clusters_; }
  const Forest& forest() const { return forest_; }

 private:
  Forest forest_;
  int clusters_;
};

// One training frame: its hand's centroid and its rotation cluster.
struct RotationExample {
  HandCentroid centroid;
  int cluster = 0;
};

// Trains on `examples` (examples[i] is images[i]'s hand), each read at its centroid moved by up
// to jitter_px in u and v, `jitters` times (as HSF's first node, §7.6.4).
RotationClassifier train_rotation_classifier(std::vector<DepthCrop> images, const std::vector<RotationExample>& examples,
                                             int clusters, const render::CameraIntrinsics& camera,
                                             const ForestOptions& forest, int jitters, double jitter_px,
                                             ForestSummary* summary = nullptr);

}  // namespace handforge::estimator
