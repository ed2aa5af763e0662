// train_rotation_hsf (thesis §7.7.2): one read of the corpus (hsf_corpus.h), the wrist rotations
// clustered, the rotation classifier grown on every frame, then each cluster's 12 forests on that
// cluster's frames alone.
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/mix64.h"
#include "estimator/hsf/hsf_corpus.h"
#include "estimator/rotation/rotation_clustered_hsf.h"

namespace handforge::estimator {

namespace {

std::vector<int> cluster_of_frames(const HsfCorpus& corpus, const RotationClusters& clusters) {
  std::vector<int> cluster;
  for (const HsfFrame& h : corpus.hands) cluster.push_back(clusters.assign(h.pose.rotation));
  return cluster;
}

// Refuses a cluster too small to grow forests from, naming it and its frame count.
std::vector<size_t> cluster_sizes(const std::vector<int>& cluster, int k, const std::string& dir) {
  std::vector<size_t> frames(static_cast<size_t>(k), 0);
  for (int c : cluster) ++frames[c];
  for (int c = 0; c < k; ++c)
    if (frames[c] < kMinClusterFrames)
      throw Error(dir + ": rotation cluster " + std::to_string(c) + " of " + std::to_string(k) + " has " +
                  std::to_string(frames[c]) + " training frames, expected >= " + std::to_string(kMinClusterFrames) +
                  " (fewer --rotation-clusters or more frames)");
  return frames;
}

RotationClassifier grow_classifier(const HsfCorpus& corpus, const std::vector<int>& cluster, int k,
                                   const HsfOptions& options, ForestSummary* summary) {
  std::vector<RotationExample> examples;
  for (size_t i = 0; i < corpus.hands.size(); ++i) examples.push_back({corpus.hands[i].centroid, cluster[i]});
  ForestOptions fo = options.wrist_forest;  // the wrist nodes' trees: the classifier decides as much as they do
  fo.threads = options.forest.threads, fo.progress = options.forest.progress;
  fo.seed = mix64(options.forest.seed ^ mix64(kHsfNodeCount + 1));
  return train_rotation_classifier(corpus.crops, examples, k, corpus.camera, fo, options.jitters, options.jitter_px,
                                   summary);
}

void add(HsfSummary& total, const HsfSummary& s) {
  total.trees = s.trees, total.threads = s.threads;
  total.samples += s.samples, total.nodes += s.nodes, total.leaves += s.leaves;
  total.max_depth = std::max(total.max_depth, s.max_depth);
  total.frames += s.frames;
  total.train_seconds += s.train_seconds;
}

}  // namespace

std::unique_ptr<RotationClusteredHsf> train_rotation_hsf(const TrainingFrames& frames, const HsfOptions& options,
                                                         int clusters, RotationHsfSummary* summary) {
  if (clusters < 2 || clusters > RotationClusters::kMaxClusters)
    throw Error("--rotation-clusters " + std::to_string(clusters) + ", expected 2.." +
                std::to_string(RotationClusters::kMaxClusters) + " (1: a plain hsf model)");
  HsfCorpus corpus = read_hsf_corpus(frames, options);
  std::vector<Eigen::Quaterniond> rotations;
  for (const HsfFrame& h : corpus.hands) rotations.push_back(h.pose.rotation);
  RotationClusters rc = RotationClusters::fit(rotations, clusters);
  const std::vector<int> cluster = cluster_of_frames(corpus, rc);
  RotationHsfSummary s;
  s.cluster_frames = cluster_sizes(cluster, clusters, corpus.dir);
  RotationClassifier classifier = grow_classifier(corpus, cluster, clusters, options, &s.classifier);

  std::vector<std::unique_ptr<HierarchicalSamplingForest>> forests;
  for (int c = 0; c < clusters; ++c) {
    std::vector<HsfFrame> hands;
    std::vector<DepthCrop> crops;
    for (size_t i = 0; i < corpus.hands.size(); ++i)
      if (cluster[i] == c) hands.push_back(corpus.hands[i]), crops.push_back(std::move(corpus.crops[i]));
    HsfSummary fs;
    forests.push_back(grow_hsf(hands, std::move(crops), corpus, options, &fs));
    add(s.forests, fs);
  }
  s.forests.skipped = corpus.skipped, s.forests.read_seconds = corpus.read_seconds;
  if (summary) *summary = s;
  const nlohmann::json record = {{"data", corpus.dir},           {"depth", depth_source_name(corpus.depth)},
                                 {"frames", corpus.hands.size()}, {"rotation_clusters", clusters},
                                 {"cluster_frames", s.cluster_frames}, {"seed", options.forest.seed}};
  return std::make_unique<RotationClusteredHsf>(std::move(rc), std::move(classifier), std::move(forests), record.dump());
}

}  // namespace handforge::estimator
