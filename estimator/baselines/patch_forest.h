#pragma once
// Patch-based forest (thesis §6.3.2, after Keskin et al. 2012 with the regression voting of Tang
// et al. 2013 / Girshick et al. 2011): every hand pixel x is a sample, features eq. 3.12
// normalised by the pixel's own depth. Trees split on the information gain (eq. 3.1) of the 16
// hand-part labels (Keskin's per-pixel part classification; `objective = kOffsets` uses eq. 3.3 on
// the 63-D joint offsets instead, as the thesis allows). Leaves hold the part histogram (eq. 3.2)
// and, per joint, the top mean-shift modes of the offsets y_k - x of the training pixels within
// `leaf.vote_radius_m` of the joint (Girshick's lambda). At test time every (strided) hand pixel
// of every tree casts its leaf's votes x + j, and per joint the densest mean-shift mode of all
// votes is the estimate. The thesis' Keskin baseline also first classifies the hand shape; that
// two-layer step is not implemented (one forest for all shapes).
#include <memory>
#include <string>

#include "estimator/baselines/joint_votes.h"
#include "estimator/baselines/mean_pose.h"
#include "estimator/baselines/pixel_voting.h"
#include "estimator/estimator.h"
#include "estimator/forest/forest.h"
#include "estimator/forest/forest_trainer.h"
#include "estimator/forest/offset_modes_leaf.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/training/training_frames.h"

namespace handforge::estimator {

inline constexpr int kHandParts = 16;  // labels 1..16 -> classes 0..15

enum class PatchObjective : uint8_t { kParts = 0, kOffsets = 1 };

struct PatchOptions {
  ForestOptions forest = default_forest();
  OffsetModesOptions leaf = default_leaf();
  VoteAggregation votes = default_votes();  // bandwidth 40 mm, 400 heaviest votes per joint
  PatchObjective objective = PatchObjective::kParts;
  int pixels_per_frame = 100;   // training pixels drawn per frame (uniform over its hand pixels)
  int test_stride = 2;          // test time: every stride-th pixel in u and v votes
  void validate() const;

  static ForestOptions default_forest() {
    ForestOptions f;
    f.trees = 3;  // Shotton et al. 2011 / Keskin et al. 2012 use 3-4 deep trees
    f.tree.max_depth = 20;
    f.tree.min_samples_leaf = 20;
    f.tree.search.candidate_features = 100;
    f.tree.search.candidate_thresholds = 10;
    return f;
  }
  // 40 mm rather than 20: on held-out frames (docs/estimators.md) 20 mm gives 27.9 mm mean / 93.5 mm
  // mean-max error, 40 mm 27.2 / 85.9 (fewer joints snap to a wrong finger's cluster).
  static VoteAggregation default_votes() {
    VoteAggregation v;
    v.mean_shift.bandwidth_m = 0.04f;
    return v;
  }
  static OffsetModesOptions default_leaf() {
    OffsetModesOptions o;
    o.mean_shift.bandwidth_m = 0.02f;
    o.mean_shift.max_modes = 1;
    o.mean_shift.max_seeds = 4;
    o.mean_shift.max_iterations = 10;
    o.vote_radius_m = 0.1f;  // about half a hand: the palm votes for the finger bases, not the tips of the other side
    o.max_votes = 64;
    return o;
  }
};

struct PatchSummary {
  ForestSummary forest;
  size_t frames = 0, skipped = 0;  // skipped: frames without hand pixels
  double read_seconds = 0;
};

class PatchForest final : public Estimator, public PartClassifier {
 public:
  PatchForest(Forest forest, PixelVoting voting, std::string training_json);
  std::string kind() const override { return "patch"; }
  // depth_m: the segmented hand (every pixel > 0 is hand), H x W, m.
  JointEstimate estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const override;
  // Per-pixel hand-part labels 1..16 (argmax of the tree-averaged histograms, eq. 3.2) at every
  // pixel with depth > 0 (all pixels, no stride); 0 elsewhere. H x W.
  cv::Mat1b classify(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const override;

  const Forest& forest() const { return forest_; }
  const std::string& training_json() const { return training_json_; }
  std::vector<uint8_t> encode() const;
  static std::unique_ptr<PatchForest> decode(BinaryReader& r);
  void save(const std::string& path) const;

 private:
  Forest forest_;
  PixelVoting voting_;
  std::string training_json_;
};

// Frames are segmented with their label maps (hand parts 1..16) before training.
std::unique_ptr<PatchForest> train_patch(const TrainingFrames& frames, const PatchOptions& options,
                                         PatchSummary* summary = nullptr);

}  // namespace handforge::estimator
