#pragma once
// Holistic regression forest (thesis §6.3.1): the whole segmented hand is ONE sample, evaluated at
// the centroid x0 of its point cloud, and regresses the offsets of all joints from it,
// j = ||_k (y_k - x0). The thesis regresses 16 skeletal parts (48-D); we regress the 21 canonical
// joints (render/hand/skeleton.h), so j is 63-D. Splits: eq. 3.12 features normalised by the
// centroid depth (eq. 6.3: the centroid pixel itself may be a hole), quality eq. 3.3 (trace of the
// 63-D covariance). Leaves: per joint the top mean-shift modes of the training offsets (eq. 3.5);
// test time: every tree votes x0 + j for each joint and the densest mode over trees wins.
#include <memory>
#include <string>

#include "estimator/baselines/joint_votes.h"
#include "estimator/baselines/mean_pose.h"
#include "estimator/estimator.h"
#include "estimator/forest/forest.h"
#include "estimator/forest/forest_trainer.h"
#include "estimator/forest/offset_modes_leaf.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/training/training_frames.h"

namespace handforge::estimator {

struct HolisticOptions {
  ForestOptions forest = default_forest();
  OffsetModesOptions leaf = default_leaf();  // bandwidth 20 mm, 2 modes per joint, every offset votes
  VoteAggregation votes = default_votes();   // bandwidth 100 mm over the trees' votes
  void validate() const;

  static ForestOptions default_forest() {
    ForestOptions f;
    f.trees = 16;  // LRF's 16 (thesis §6.6.1); the holistic cost per tree is ~20 node tests
    f.tree.max_depth = 20;
    f.tree.min_samples_leaf = 5;
    f.tree.search.candidate_features = 500;
    f.tree.search.candidate_thresholds = 20;
    f.samples_per_tree = 0;
    return f;
  }
  // A wide kernel: T trees x 2 modes are few votes per joint, and a narrow kernel picks the
  // densest of a few scattered votes, an outlier as often as not (docs/estimators.md: on held-out
  // frames 20 mm gives 32.3 mm mean error, 50 mm 29.7 mm, 100 mm 29.4 mm).
  static VoteAggregation default_votes() {
    VoteAggregation v;
    v.mean_shift.bandwidth_m = 0.1f;
    return v;
  }
  static OffsetModesOptions default_leaf() {
    OffsetModesOptions o;
    o.mean_shift.bandwidth_m = 0.02f;
    o.mean_shift.max_modes = 2;
    o.mean_shift.max_seeds = 8;
    return o;
  }
};

struct HolisticSummary {
  ForestSummary forest;
  size_t frames = 0, skipped = 0;  // skipped: frames without hand pixels
  double read_seconds = 0;
};

class HolisticForest final : public Estimator {
 public:
  HolisticForest(Forest forest, JointOffsets mean_offsets, OffsetModesOptions leaf, VoteAggregation votes,
                 std::string training_json);
  std::string kind() const override { return "holistic"; }
  // depth_m: the segmented hand (every pixel > 0 is hand), H x W, m.
  JointEstimate estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const override;

  const Forest& forest() const { return forest_; }
  const std::string& training_json() const { return training_json_; }
  std::vector<uint8_t> encode() const;
  static std::unique_ptr<HolisticForest> decode(BinaryReader& r);
  void save(const std::string& path) const;

 private:
  Forest forest_;
  JointOffsets mean_offsets_;  // fallback for a joint without votes
  OffsetModesOptions leaf_;
  VoteAggregation votes_;
  std::string training_json_;
};

// Frames are segmented with their label maps (hand parts 1..16) before training.
std::unique_ptr<HolisticForest> train_holistic(const TrainingFrames& frames, const HolisticOptions& options,
                                               HolisticSummary* summary = nullptr);

}  // namespace handforge::estimator
