#include "estimator/rotation/rotation_clustered_hsf.h"

#include <algorithm>
#include <optional>

#include "core/error.h"
#include "estimator/hand_centroid.h"
#include "estimator/model_file/model_file.h"
#include "estimator/rotation/hypothesis_allocation.h"

namespace handforge::estimator {

RotationClusteredHsf::RotationClusteredHsf(RotationClusters clusters, RotationClassifier classifier,
                                           std::vector<std::unique_ptr<HierarchicalSamplingForest>> forests,
                                           std::string training_json)
    : clusters_(std::move(clusters)), classifier_(std::move(classifier)), forests_(std::move(forests)),
      training_json_(std::move(training_json)) {
  const size_t k = static_cast<size_t>(clusters_.size());
  if (classifier_.clusters() != clusters_.size() || forests_.size() != k)
    throw Error("hsf-rotation: " + std::to_string(k) + " rotation clusters, a classifier over " +
                std::to_string(classifier_.clusters()) + " and " + std::to_string(forests_.size()) +
                " clusters' forests, expected the same count");
  for (size_t c = 1; c < k; ++c)
    if (!(forests_[c]->camera() == forests_[0]->camera()) || !(forests_[c]->shape() == forests_[0]->shape()) ||
        forests_[c]->search().samples != forests_[0]->search().samples ||
        forests_[c]->search().hypotheses != forests_[0]->search().hypotheses)
      throw Error("hsf-rotation: cluster " + std::to_string(c) +
                  "'s forests have another camera, hand shape or search than cluster 0's, expected the same");
}

void RotationClusteredHsf::set_search(const HsoOptions& search) {
  for (const auto& f : forests_) f->set_search(search);
}

JointEstimate RotationClusteredHsf::search_clusters(const cv::Mat1f& depth_m, const HandCentroid& centroid,
                                                    const std::vector<int>& hypotheses) const {
  const bool several = std::count_if(hypotheses.begin(), hypotheses.end(), [](int n) { return n > 0; }) > 1;
  std::optional<HsoBest> best;
  for (size_t c = 0; c < forests_.size(); ++c) {
    if (hypotheses[c] == 0) continue;
    HsoBest b = forests_[c]->search_best(depth_m, centroid, hypotheses[c], several);
    if (!best || b.golden_energy < best->golden_energy) best = std::move(b);  // eq. 7.2 across clusters
  }
  return best->joints;
}

JointEstimate RotationClusteredHsf::estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const {
  forests_.front()->require_camera(camera);
  const auto centroid = hand_centroid(depth_m, camera);
  if (!centroid) return {};
  const std::vector<double> posterior = classifier_.posterior(depth_m, *centroid, camera);
  return search_clusters(depth_m, *centroid, allocate_hypotheses(posterior, search().hypotheses));
}

JointEstimate RotationClusteredHsf::estimate_given_truth(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                                                         const render::HandPose& truth) const {
  forests_.front()->require_camera(camera);
  const auto centroid = hand_centroid(depth_m, camera);
  if (!centroid) return {};
  std::vector<int> hypotheses(forests_.size(), 0);
  hypotheses[clusters_.assign(truth.rotation)] = search().hypotheses;
  return search_clusters(depth_m, *centroid, hypotheses);
}

void RotationClusteredHsf::save(const std::string& path) const { write_model_file(path, kind(), encode()); }

}  // namespace handforge::estimator
