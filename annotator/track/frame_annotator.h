#pragma once
// The fit of one frame (docs/design.md §7, thesis §4.1.1): clicks -> pose database match (steps 3-5,
// annotator/nn/nn_fit.h) -> segmentation with the match's wrist (generator/segment/) -> PSO
// refinement seeded with the matches and the previous frame's fit (annotator/fit/pose_fitter.h) ->
// joints, energy, review flags -> the fitted model's labels transferred to the real foreground
// (annotator/transfer/). In joints mode (IK, thesis §7.7) the pose comes from fit_ik on given 3D
// joints instead, and the energy is evaluated at it.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "annotator/click/click_file.h"
#include "annotator/click/click_observation.h"
#include "annotator/fit/ik_fit.h"
#include "annotator/fit/pose_fitter.h"
#include "annotator/nn/nn_fit.h"
#include "annotator/track/annotation_record.h"
#include "annotator/transfer/label_transfer.h"
#include "generator/posedb/pose_database.h"
#include "generator/segment/hand_segmentation.h"
#include "render/hand/hand_mesh.h"
#include "render/raycast/hand_renderer.h"

namespace handforge::annotator {

// A learned hand / non-hand segmentation: the depth with non-hand pixels set to 0 (AnnotateOptions::foreground).
using ForegroundFunction = std::function<cv::Mat1f(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera)>;

struct AnnotateOptions {
  ClickObservationOptions clicks;
  generator::SegmentationOptions segmentation;
  // Optional learned hand / non-hand segmentation run before the blob and its wrist cut: the depth
  // it returns (non-hand pixels 0) is what the blob is found in. The caller supplies it, e.g. the
  // segmentation forest (estimator/segmentation, thesis §7.6.2) through `annotate fit
  // --segment-model`; the annotator itself does not depend on the estimators (docs/design.md §1).
  // Clicks still read the raw depth. foreground_name identifies it (resume, reports).
  ForegroundFunction foreground;
  std::string foreground_name;
  NnFitOptions nn;
  PoseFitOptions fit;             // PSO: 64 x 30 (FORTH) by default
  // Frames fitted without clicks of their own (tracking: seeded by the previous frame's fit, next
  // to the answer) may use a smaller swarm than fit.swarm: these replace its size / generations.
  std::optional<int> tracked_particles, tracked_generations;
  IkOptions ik;                   // joints mode and the starting frame's shape
  LabelTransferOptions transfer;
  int nn_seeds = 4;               // best NN candidates seeding the swarm, 1..64
  // Review thresholds (a frame above any is flagged, annotation_record.h):
  double max_energy = 40.0;       // total fit energy E (pose_fitter.h units)
  double max_depth_energy = 30.0; // the depth term alone, mm per observed pixel
  double max_click3d_mm = 12.0;   // mean distance of the fitted joints to the visible clicks
  double max_click2d_px = 10.0;   // mean pixel distance to the occluded clicks
  int min_hand_pixels = 100;      // segmentations smaller than this are flagged
  bool labels = true;             // render and transfer part labels

  void validate() const;  // every part's validate(); thresholds > 0; nn_seeds in range
  SwarmOptions tracked_swarm() const;  // fit.swarm with the tracked frames' size / generations
};

// Per-frame inputs beyond the depth.
struct FrameInput {
  std::string frame;   // frame id
  uint64_t index = 0;
  cv::Mat1f depth;     // H x W, m, 0 = missing: the raw frame (background and all)
  const FrameClicks* clicks = nullptr;  // this frame's clicks, if any
  // Joints mode: target joints (m, camera frame), missing ones nullopt.
  std::optional<std::array<std::optional<Eigen::Vector3d>, render::kJointCount>> joints;
  std::optional<render::HandPose> previous;  // the previous frame's fit (tracking)
};

struct FrameFit {
  AnnotationRecord record;
  cv::Mat1b labels;      // H x W transferred part labels (empty when options.labels is off)
  cv::Mat1b foreground;  // H x W segmentation mask
  PoseFitSummary fit;    // the PSO's summary (zero in joints mode)
};

class FrameAnnotator {
 public:
  // model: of the hand's side (render::load_model_or_default), for the joints and the label maps;
  // fitting_model: renders the PSO's hypotheses (render::load_fitting_model: the bundled fitting
  // mesh for the default hand, whose coarse generations then render the bundled coarse fitting
  // mesh, render::load_coarse_fitting_model), with the same skeleton; shape: the subject's (starting frame);
  // db: needed for frames with clicks (may be null in joints mode). The database must outlive this.
  FrameAnnotator(const render::HandModel& model, const render::HandModel& fitting_model,
                 const render::HandShape& shape,
                 const generator::PoseDatabase* db, const render::CameraIntrinsics& camera,
                 const AnnotateOptions& options);
  ~FrameAnnotator();

  // nullopt when the frame cannot be fitted: no previous fit and fewer than 3 visible clicks with
  // depth (the reason is in `why`). Throws Error on bad input (clicks outside the image, ...).
  std::optional<FrameFit> fit(const FrameInput& input, std::string* why = nullptr);

  // The frame at a given pose, without a search: segmentation with the pose's joints, energy,
  // review flags and labels exactly as fit() computes them for the pose it found (used to merge a
  // frame's forward and backward tracks, annotate_dataset.h). Throws Error on bad input as fit().
  FrameFit evaluate(const FrameInput& input, const render::HandPose& pose);

  const render::HandShape& shape() const { return shape_; }

 private:
  // The frame's clicks observed in its depth: the record's frame, source (clicks / tracked), click
  // counts and warnings, and the target's camera, previous fit and click terms.
  ClickObservations observe(const FrameInput& input, AnnotationRecord& r, FitTarget& target) const;
  // The learned foreground (options.foreground) if any, then the blob and its wrist cut.
  generator::SegmentationResult segment(const cv::Mat1f& depth, const generator::SegmentationHints& hints) const;
  // The record of out.record.pose: joints, energy, click residuals, review flags, labels.
  void finish(const FitTarget& target, const cv::Mat1b& foreground, const ClickObservations& obs, FrameFit& out);

  render::HandModel model_;
  render::HandShape shape_;
  const generator::PoseDatabase* db_;
  render::CameraIntrinsics camera_;
  AnnotateOptions options_;
  std::unique_ptr<PoseFitter> fitter_;
  std::unique_ptr<render::HandRenderer> renderer_;  // labels at the fitted pose (one thread)
};

// Joints (m, camera frame) of `pose` with `shape` on `model`.
std::array<Eigen::Vector3d, render::kJointCount> fitted_joints(const render::HandModel& model,
                                                               const render::HandShape& shape,
                                                               const render::HandPose& pose);

}  // namespace handforge::annotator
