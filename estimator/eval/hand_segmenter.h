#pragma once
// How a frame is segmented before a pose estimator sees it (the estimators expect a segmented
// hand: every pixel > 0 is hand, thesis §6.3):
//   labels  the ground-truth part labels 1..16 (segment_by_labels; evaluation of a labelled set,
//           the thesis' protocol: "a depth image I of a segmented hand");
//   blob    the nearest connected blob in a depth band with the wrist cut, from depth alone, for
//           unlabelled or live frames (generator/segment/hand_segmentation.h, the annotator's
//           segmentation without hints: the cut plane from the blob's principal axis);
//   none    the frame is used as given (already segmented);
//   forest  the segmentation forest (estimator/segmentation/segmentation_forest.h, thesis §7.6.2),
//           from depth alone;
//   custom  a caller-supplied function.
#include <functional>
#include <string>

#include <opencv2/core.hpp>

#include "estimator/estimator.h"
#include "generator/segment/hand_segmentation.h"
#include "render/camera/camera.h"

namespace handforge::estimator {

// Per-frame hand segmentation from depth alone: depth (m) in, the hand's depth (other pixels 0) out.
using Segmenter = std::function<cv::Mat1f(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera)>;

struct SegmentedEstimate {
  cv::Mat1f segmented;  // the hand's depth the estimate was made from
  JointEstimate estimate;
};

enum class SegmentationKind { kLabels, kBlob, kNone, kCustom };

struct HandSegmentation {
  SegmentationKind kind = SegmentationKind::kLabels;
  generator::SegmentationOptions blob = live_blob_options();  // kBlob
  bool refine_blob = true;   // kBlob with its wrist cut: cut again at the estimate (segment_and_estimate)
  Segmenter custom;          // kCustom
  std::string custom_name;   // kCustom: what it is, for reports ("segmentation forest seg.hfm")

  // "labels", "blob", "none", or the path of a segmentation model file (written by
  // `handforge train --kind segmentation`), which is loaded as a kCustom segmenter. Throws Error
  // naming `what` (e.g. "--segment") otherwise.
  // The blob's settings for the estimators: a 15 cm band, no forearm stub (the forests are trained
  // on hand pixels, labels 1..16, without one; 1 cm would keep the palm's base, which reaches below
  // the wrist joint, but with an estimated wrist the forearm it also keeps costs more), no hole
  // filling (the estimators read depth alone);
  // the refined band starts 3 cm in front of the nearest estimated joint (chosen on a 500-frame
  // development set, docs/evaluation.md: 2-4 cm within 1 mm of each other, 10 cm much worse).
  static generator::SegmentationOptions live_blob_options();
  static HandSegmentation from_name(const std::string& name, const std::string& what);
  bool needs_labels() const { return kind == SegmentationKind::kLabels; }
  std::string describe() const;  // for reports: "ground-truth labels 1..16", ...
  void validate() const;         // throws Error (custom without a function, bad blob options)
  // depth_m: H x W, m; labels: H x W part labels (only read by kLabels; may be empty otherwise).
  cv::Mat1f apply(const cv::Mat1f& depth_m, const cv::Mat1b& labels, const render::CameraIntrinsics& camera) const;
  // apply(), then the estimate. The blob with its wrist cut is refined by the estimate (refine_blob):
  // the first estimate's joints become the segmentation's hints (annotator-style: the band starts in
  // front of the nearest estimated joint, the cut plane goes through the estimated wrist, normal to
  // wrist -> MCPs, instead of the blob's principal axis), and the hand is estimated again from that.
  SegmentedEstimate segment_and_estimate(const Estimator& estimator, const cv::Mat1f& depth_m, const cv::Mat1b& labels,
                                         const render::CameraIntrinsics& camera) const;
};

}  // namespace handforge::estimator
