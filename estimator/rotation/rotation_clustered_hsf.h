#pragma once
// HSO over the full sphere of global rotations (thesis §7.7.2, Fig. 7.11, after Sharp et al.
// 2015): the rotation space quantised into K clusters (rotation_clusters.h), one set of
// hierarchical sampling forests per cluster trained on that cluster's frames, and a rotation
// classifier (rotation_classifier.h) whose posterior decides where HSO searches: each cluster
// runs its share of the N hypotheses (hypothesis_allocation.h) and the golden energy (eq. 7.2)
// chooses among all of them. estimate_given_truth runs all N in the frame's true cluster
// instead (the thesis' "conditioned on ground-truth global rotation").
//
// Model kind "hsf-rotation" (estimator/model_file/model_file.h container):
//   u32 version; str training record; u32 K; K centres (f64 w, x, y, z);
//   the classifier's forest (K-class histogram leaves, forest_codec.h); K hsf payloads (hsf_codec.cpp).
// Every cluster's forests pose and render with the same hand shape (the mean of all training
// frames'), so their golden energies compare.
#include <memory>
#include <string>
#include <vector>

#include "estimator/hsf/hierarchical_sampling_forest.h"
#include "estimator/rotation/rotation_classifier.h"
#include "estimator/rotation/rotation_clusters.h"

namespace handforge::estimator {

class RotationClusteredHsf final : public HsoEstimator, public TruthConditioned {
 public:
  // Throws Error when the classifier, the clusters and the forests disagree on K, or the forests
  // on their camera or shape.
  RotationClusteredHsf(RotationClusters clusters, RotationClassifier classifier,
                       std::vector<std::unique_ptr<HierarchicalSamplingForest>> forests, std::string training_json);
  std::string kind() const override { return "hsf-rotation"; }
  JointEstimate estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const override;
  JointEstimate estimate_given_truth(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                                     const render::HandPose& truth) const override;

  const HsoOptions& search() const override { return forests_.front()->search(); }
  void set_search(const HsoOptions& search) override;  // every cluster's

  const RotationClusters& clusters() const { return clusters_; }
  const RotationClassifier& classifier() const { return classifier_; }
  const HierarchicalSamplingForest& cluster_forests(int cluster) const { return *forests_[cluster]; }

  std::vector<uint8_t> encode() const;
  // Throws Error naming the file on any inconsistency.
  static std::unique_ptr<RotationClusteredHsf> decode(BinaryReader& r);
  void save(const std::string& path) const;

 private:
  // HSO with `hypotheses[c]` hypotheses in cluster c, the lowest golden energy winning.
  JointEstimate search_clusters(const cv::Mat1f& depth_m, const HandCentroid& centroid,
                                const std::vector<int>& hypotheses) const;

  RotationClusters clusters_;
  RotationClassifier classifier_;
  std::vector<std::unique_ptr<HierarchicalSamplingForest>> forests_;
  std::string training_json_;
};

// Fewest training frames a cluster's forests are grown from: each node's leaves need a few
// frames' samples per mixture component (HsfOptions::forest's min_samples_leaf, 10).
inline constexpr size_t kMinClusterFrames = 10;

struct RotationHsfSummary {
  HsfSummary forests;                  // summed over the clusters
  std::vector<size_t> cluster_frames;  // training frames per cluster
  ForestSummary classifier;
};

// Clusters the frames' wrist rotations into `clusters` (2..RotationClusters::kMaxClusters), trains
// the classifier on all frames and each cluster's forests on its own (options as train_hsf's);
// throws Error naming a cluster with fewer than kMinClusterFrames frames.
std::unique_ptr<RotationClusteredHsf> train_rotation_hsf(const TrainingFrames& frames, const HsfOptions& options,
                                                         int clusters, RotationHsfSummary* summary = nullptr);

}  // namespace handforge::estimator
