#pragma once
// The "mean pose" reference (docs/estimators.md): every frame gets the training set's mean joint offsets
// from the hand centroid, placed at the frame's own centroid. A forest that does not beat it by a
// wide margin has learnt nothing from the depth image beyond where the hand is.
#include <array>
#include <memory>
#include <string>

#include "estimator/estimator.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/training/training_frames.h"

namespace handforge::estimator {

using JointOffsets = std::array<Eigen::Vector3d, render::kJointCount>;  // m, joint - centroid

class MeanPoseEstimator final : public Estimator {
 public:
  explicit MeanPoseEstimator(JointOffsets offsets, std::string training_json = "{}")
      : offsets_(offsets), training_json_(std::move(training_json)) {}
  std::string kind() const override { return "mean-pose"; }
  // depth_m: the segmented hand (every pixel > 0 is hand), H x W, m.
  JointEstimate estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const override;

  const JointOffsets& offsets() const { return offsets_; }
  const std::string& training_json() const { return training_json_; }
  std::vector<uint8_t> encode() const;
  static std::unique_ptr<MeanPoseEstimator> decode(BinaryReader& r);
  void save(const std::string& path) const;

 private:
  JointOffsets offsets_;
  std::string training_json_;
};

struct MeanPoseSummary {
  size_t frames = 0, skipped = 0;  // skipped: frames without hand pixels
  double seconds = 0;
};

// Mean of (joint - centroid of the label-segmented hand) over the dataset's frames.
std::unique_ptr<MeanPoseEstimator> train_mean_pose(const TrainingFrames& frames, MeanPoseSummary* summary = nullptr);

}  // namespace handforge::estimator
