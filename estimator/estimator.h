#pragma once
// One interface for every pose estimator (docs/estimators.md): a depth frame and its camera in,
// the 21 canonical joints (render/hand/skeleton.h order) with a confidence each out. Baselines,
// the segmentation-gated live runner and the evaluation all talk to estimators through this.
#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "render/camera/camera.h"
#include "render/hand/joint_positions.h"
#include "render/hand/pose.h"
#include "render/hand/skeleton.h"

namespace handforge::estimator {

struct JointEstimate {
  bool found = false;  // false: no hand in the frame (joints undefined)
  std::array<Eigen::Vector3d, render::kJointCount> xyz_m = render::zero_joints();  // camera frame, m
  std::array<double, render::kJointCount> confidence{};      // 0..1, higher = more certain
  // The pose parameters the joints come from, for estimators that fit a pose (HSO); what a
  // SequenceEstimator is told of the previous frame.
  std::optional<render::HandPose> pose;
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  // Short kind name as stored in model files and printed in reports ("holistic", "patch", ...).
  virtual std::string kind() const = 0;
  // depth: H x W, m, 0 = missing (docs/design.md §3); camera: intrinsics of that frame. The forest
  // baselines expect a SEGMENTED hand, as the thesis' inputs (§6.3): every pixel > 0 is hand; use
  // segment_by_labels() (ground truth) or the segmentation forest first. Thread-safe:
  // const and free of shared mutable state, so several frames may be estimated concurrently.
  virtual JointEstimate estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const = 0;
};

// Estimators with a per-pixel hand-part classification step (the patch and STR forests): the
// evaluation scores it with eq. 4.1 over the 16 parts (thesis Fig. 5.5).
class PartClassifier {
 public:
  virtual ~PartClassifier() = default;
  // Part labels 1..16 at every pixel with depth > 0 of the segmented hand, 0 elsewhere. H x W.
  virtual cv::Mat1b classify(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const = 0;
};

// Estimators that can be told a frame's true pose parameters, for ablations that take one stage's
// answer from the ground truth (HSO in the true rotation cluster, thesis Fig. 7.11:
// estimator/rotation/rotation_clustered_hsf.h; `handforge eval --true-rotation-cluster`).
class TruthConditioned {
 public:
  virtual ~TruthConditioned() = default;
  virtual JointEstimate estimate_given_truth(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                                             const render::HandPose& truth) const = 0;
};

// Estimators that can follow a sequence (HSO's temporal term, thesis §7.6.1): told the pose they
// chose for the previous frame (JointEstimate::pose), they weigh it beside their own samples.
// `handforge eval --temporal` and `run --temporal` chain the frames of a sequence through it
// (estimator/following_estimator.h).
class SequenceEstimator {
 public:
  virtual ~SequenceEstimator() = default;
  virtual JointEstimate estimate_following(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                                           const render::HandPose& previous) const = 0;
};

}  // namespace handforge::estimator
