#pragma once
// The semi-supervised transductive regression (STR) forest (thesis Ch. 5): trained on synthetic
// frames, labelled real frames paired with their synthetic re-renders and unlabelled real frames
// (str_training_data.h) with STR's hybrid quality (str_quality.h, str_trainer.h), and tested like
// a Hough forest (§5.5.1): every (strided) hand pixel of the segmented hand passes down every tree,
// the leaves' viewpoint histograms vote for the frame's viewpoint and their offset modes for the
// 21 joints. Without a kinematic model the densest mean-shift mode of a joint's votes is its
// estimate (as the patch forest); with one (trained with a pose database) the votes are refined
// by eq. 5.12-5.15 (kinematic_refinement.h).
#include <memory>
#include <optional>
#include <string>

#include "estimator/baselines/joint_votes.h"
#include "estimator/baselines/mean_pose.h"
#include "estimator/baselines/pixel_voting.h"
#include "estimator/estimator.h"
#include "estimator/forest/forest.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/str/kinematic_refinement.h"
#include "estimator/str/str_trainer.h"
#include "estimator/str/str_training_data.h"

namespace handforge::estimator {

struct StrOptions {
  StrForestOptions forest = default_forest();
  StrDataOptions data;
  VoteAggregation votes = default_votes();
  int test_stride = 2;
  std::string posedb;            // pose database file for the refinement; "" = no refinement
  RefinementOptions refinement;
  void validate() const;         // throws Error naming the field

  static StrForestOptions default_forest();
  static VoteAggregation default_votes();
};

struct StrSummary {
  ForestSummary forest;
  StrDataSummary data;
  StrTreeTaskCounts tasks;
  bool refinement = false;
  int pose_database = 0;  // poses the kinematic model was fitted to
};

// The forest's votes for one frame (§5.5.1): per joint the weighted votes, and the viewpoint histogram.
struct StrVotes {
  std::array<std::vector<WeightedPoint>, render::kJointCount> joints;
  std::vector<double> viewpoints;  // kViewpoints weights (all 0 for a model without refinement)
  int viewpoint() const;           // the most voted viewpoint
};

class StrForest final : public Estimator, public PartClassifier {
 public:
  StrForest(Forest forest, PixelVoting voting, std::optional<KinematicModel> refinement, std::string training_json);
  std::string kind() const override { return "str"; }
  // depth_m: the segmented hand (every pixel > 0 is hand).
  JointEstimate estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const override;
  StrVotes votes(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const;
  // Per-pixel part labels 1..16 at every pixel with depth (argmax of the tree-averaged part histograms).
  cv::Mat1b classify(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const override;

  const Forest& forest() const { return forest_; }
  bool refines() const { return refinement_.has_value(); }
  const std::string& training_json() const { return training_json_; }
  // Replaces the kinematic refinement (std::nullopt: the densest vote mode again) without touching
  // the trees; the training record's "posedb" becomes `posedb`. A forest trained with --posedb DB and
  // one trained without it and refined by DB here are the same bytes.
  void set_refinement(std::optional<KinematicModel> refinement, const std::string& posedb);
  std::vector<uint8_t> encode() const;
  static std::unique_ptr<StrForest> decode(BinaryReader& r);
  void save(const std::string& path) const;

 private:
  Forest forest_;
  PixelVoting voting_;
  std::optional<KinematicModel> refinement_;
  std::string training_json_;
};

std::unique_ptr<StrForest> train_str(const std::string& synthetic_dir, const std::string& real_dir,
                                     const std::string& pairs_dir, const StrOptions& options,
                                     StrSummary* summary = nullptr);

}  // namespace handforge::estimator
