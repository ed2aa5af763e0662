#pragma once
// Runs an estimator over a native dataset (dataset format v1) and computes the thesis §4.3
// metrics against its ground truth: pose errors per joint and per frame (eq. 4.2-4.5, in any joint
// set of render/hand/joint_sets.h) and, when the frames are segmented from depth rather than by
// their labels, the per-pixel hand / non-hand accuracy of that segmentation (eq. 4.1), and for the
// patch and STR forests (PartClassifier) the per-pixel accuracy of their hand-part classification
// (eq. 4.1 over 16 parts).
// Frames are read in order in chunks, estimated in parallel (TBB), and accumulated in frame
// order, so every number and every exported byte is the same at any thread count; memory is one
// chunk of frames, independent of the dataset size.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "estimator/estimator.h"
#include "estimator/eval/example_frame.h"
#include "estimator/eval/hand_segmenter.h"
#include "estimator/eval/pixel_accuracy.h"
#include "estimator/eval/pose_error_accumulator.h"
#include "estimator/training/training_frames.h"
#include "render/camera/camera.h"

namespace handforge::estimator {

struct DatasetEvalOptions {
  std::optional<DepthSource> depth;   // nullopt: noisy when the dataset has it, else clean
  std::string joint_set = "canonical21";  // joints scored: canonical21, icvl16, nyu14, msra21, thesis16
  HandSegmentation segmentation;      // default: the ground-truth labels
  int max_threshold_mm = 80;          // fraction-within curve at 0..max mm
  uint64_t max_frames = 0;            // first N frames; 0 = all
  int threads = 0;                    // 0 = all cores
  size_t chunk_frames = 256;          // frames in memory at once
  bool progress = false;              // progress bar on stderr
  // Optional public-format files (estimator/eval/public_format.h): our predictions and the
  // dataset's ground truth in the `export_format` layout, one line per frame, named by the frame's depth file
  // ("depth/00000042.png").
  std::string export_predictions, export_truth;
  std::string export_format = "icvl";
  // Keep every labelled frame's FrameScore (DatasetEvaluation::per_frame): the error over time of a
  // sequence (thesis Figs. 5.6 / 5.7). Memory then grows by one small record per frame.
  bool per_frame = false;
  // Give a TruthConditioned estimator each frame's true pose parameters (frames.jsonl's pose): HSO
  // in the frame's true rotation cluster (thesis Fig. 7.11; eval --true-rotation-cluster). A frame
  // without them is refused.
  bool given_truth = false;
  // Estimate the frames of each sequence in order, each told the pose chosen for the frame before
  // it (a SequenceEstimator: HSO's temporal term, thesis §7.6.1; eval --temporal). Sequences run
  // in parallel, their frames one after the other, so results do not depend on the thread count.
  // A frame outside a sequence is refused.
  bool temporal = false;
  void validate() const;              // throws Error naming the field
};

// One labelled frame's joint errors, D_avg and D_max (eq. 4.2 / 4.3), in the joint set scored.
struct FrameScore {
  std::string frame;                       // the dataset's frame id
  std::optional<double> mean_mm, max_mm;   // absent: the estimator found no hand (a failure)
  std::vector<double> joint_mm;            // per joint, in the joint set's order; empty on a failure
};

struct DatasetEvaluation {
  explicit DatasetEvaluation(PoseErrorAccumulator accumulator) : errors(std::move(accumulator)) {}
  std::string dir, estimator, depth, joint_set, segmentation;
  render::CameraIntrinsics camera;
  PoseErrorAccumulator errors;
  // eq. 4.1 over the pixels with depth, classes 0 non-hand / 1 hand; only for segmentation from
  // depth (blob, custom), where the labels are the truth.
  std::optional<PixelAccuracy> segmentation_accuracy;
  // eq. 4.1 over the 16 hand parts (labels 1..16) for estimators with a per-pixel part
  // classification step (PartClassifier: the patch and STR forests), on the ground-truth hand
  // pixels the estimator saw.
  std::optional<PixelAccuracy> part_accuracy;
  uint64_t unlabelled = 0;   // frames without joints, skipped
  std::vector<FrameScore> per_frame;  // in frame order; only with DatasetEvalOptions::per_frame
  std::vector<ExampleFrame> examples;
  double seconds = 0;
  double frames_per_second = 0;   // of the whole loop (decoding, segmentation, estimation)
  int threads = 0;
};

// Names of the part_accuracy classes: "background", then the thesis' part codes P, T1 .. L3.
const std::vector<std::string>& part_class_names();

DatasetEvaluation evaluate_dataset(const Estimator& estimator, const std::string& dir, const DatasetEvalOptions& options);

}  // namespace handforge::estimator
