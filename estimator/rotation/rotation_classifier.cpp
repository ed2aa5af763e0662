#include "estimator/rotation/rotation_classifier.h"

#include <string>

#include "core/error.h"
#include "estimator/forest/class_histogram_leaf.h"
#include "estimator/forest/quality_function.h"
#include "generator/sampling/random.h"

namespace handforge::estimator {

RotationClassifier::RotationClassifier(Forest forest, int clusters) : forest_(std::move(forest)), clusters_(clusters) {
  if (forest_.trees.empty()) throw Error("rotation classifier has no trees");
  for (const Tree& t : forest_.trees)
    for (uint32_t p = 0; p < t.payload_count(); ++p)
      if (t.payload(p).size() != static_cast<size_t>(clusters_))
        throw Error("rotation classifier leaf " + std::to_string(p) + " has " + std::to_string(t.payload(p).size()) +
                    " probabilities, expected one per rotation cluster (" + std::to_string(clusters_) + ")");
}

std::vector<double> RotationClassifier::posterior(const cv::Mat1f& depth_m, const HandCentroid& centroid,
                                                  const render::CameraIntrinsics& camera) const {
  const DepthMatView image(depth_m);
  const FeaturePoint point = feature_point(centroid.u, centroid.v, centroid.xyz_m.z(), camera);  // eq. 6.3
  std::vector<double> p(static_cast<size_t>(clusters_), 0.0);
  for (const Tree& t : forest_.trees) {
    const std::span<const float> leaf = t.payload(t.leaf(image, point).payload);
    for (int c = 0; c < clusters_; ++c) p[c] += leaf[c];
  }
  for (double& v : p) v /= static_cast<double>(forest_.trees.size());  // eq. 3.2
  return p;
}

RotationClassifier train_rotation_classifier(std::vector<DepthCrop> images, const std::vector<RotationExample>& examples,
                                             int clusters, const render::CameraIntrinsics& camera,
                                             const ForestOptions& forest, int jitters, double jitter_px,
                                             ForestSummary* summary) {
  TrainingSet data;
  data.images = std::move(images);
  data.label_count = clusters;
  for (uint32_t i = 0; i < examples.size(); ++i) {
    const HandCentroid& c = examples[i].centroid;
    for (int s = 0; s < jitters; ++s) {
      generator::Rng rng(generator::stream_seed(forest.seed, i, 99, s));
      const double u = c.u + rng.uniform(-jitter_px, jitter_px), v = c.v + rng.uniform(-jitter_px, jitter_px);
      data.samples.push_back({i, feature_point(u, v, c.xyz_m.z(), camera)});
      data.labels.push_back(static_cast<uint16_t>(examples[i].cluster));
    }
  }
  ForestOptions fo = forest;
  fo.progress_label = "train rotation classifier";
  return RotationClassifier(train_forest(data, InformationGain(), ClassHistogramLeaf(), fo, summary), clusters);
}

}  // namespace handforge::estimator
