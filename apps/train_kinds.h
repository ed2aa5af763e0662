#pragma once
// The per-kind half of `handforge train` (apps/train.cpp is the command line): each kind maps the
// options that apply to it onto its estimator's training options, trains, writes the model file
// (or with --shard its model shard, estimator/model_file/model_shard.h) and prints its summary.
// Which options a kind takes is checked before any of this runs (train_option_kinds).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estimator/str/kinematic_refinement.h"
#include "estimator/estimator.h"
#include "estimator/segmentation/segmentation_forest.h"
#include "estimator/training/training_frames.h"

namespace handforge::apps {

struct TrainArgs {
  std::string kind, data, depth = "clean", out, validate;
  size_t frames = 0;
  std::optional<int> trees, max_depth, features, thresholds, min_leaf, node_reservoir, pixels;
  std::optional<size_t> samples;
  std::optional<double> radius, leaf_bandwidth, vote_bandwidth;
  std::optional<int> modes, stride;
  std::optional<double> vote_radius;
  std::string objective = "parts";
  std::string topology = "geodesic", parts = "thesis16";
  std::optional<std::string> topology_points;
  std::optional<uint64_t> topology_seed;
  std::optional<double> min_gain_mm2;
  std::optional<int> error_depth;
  std::optional<int> hso_samples, hso_hypotheses, jitters;
  int rotation_clusters = 1;  // hsf: >= 2 trains an hsf-rotation model
  bool no_error_regressor = false, all_frames_every_stage = false, refine_parts = false;
  int threads = 0;
  uint64_t seed = 0;
  std::string shard;  // "K/N": grow only that shard of the trees (core/shard.h)
  std::string real, pairs, posedb;  // str
  std::optional<double> tss_probability, t_alpha, t_beta, omega;
  bool no_unsupervised = false, labelled_share_votes = false;
  std::optional<double> real_weight;
  estimator::RefinementOptions refinement;  // str with --posedb
  double augment_deg = 0;
  int augment_copies = 0;
  std::string max_memory;  // empty: the machine's available memory
  bool quiet = false;
};

// What one kind trained: a pose estimator, or (segmentation) a hand segmenter.
struct TrainedModel {
  std::unique_ptr<estimator::Estimator> pose;
  std::unique_ptr<estimator::HandSegmenter> segmenter;
};

// The kinds in the order --help lists them.
const std::vector<std::string>& train_kinds();

// Trains a.kind from frames selected by `frames` and writes a.out; throws Error naming the option.
TrainedModel train_kind(const TrainArgs& a, const estimator::TrainingFrameOptions& frames);

// "a, b or c", for messages that list choices.
std::string or_list(const std::vector<std::string>& words);

// "Trees T (default: holistic 16, patch 3, ...)": each kind's default read from its option
// structs, so that --help cannot drift from them.
enum class ForestSetting { kTrees, kMaxDepth, kFeatures, kThresholds, kMinLeaf };
std::string per_kind_defaults(ForestSetting setting);

}  // namespace handforge::apps
