#pragma once
// How a frame is segmented before a pose estimator sees it (the estimators expect a segmented
// hand: every pixel > 0 is hand, thesis §6.3):
//   labels  the ground-truth part labels 1..16 (segment_by_labels; evaluation of a labelled set,
//           the thesis' protocol: "a depth image I of a segmented hand");
//   blob    the nearest connected blob in a depth band (estimator/live/nearest_blob.h), from depth
//           alone, for unlabelled or live frames;
//   none    the frame is used as given (already segmented);
//   forest  the segmentation forest (estimator/segmentation/segmentation_forest.h, thesis §7.6.2),
//           from depth alone;
//   custom  a caller-supplied function.
#include <functional>
#include <string>

#include <opencv2/core.hpp>

#include "estimator/live/nearest_blob.h"
#include "render/camera/camera.h"

namespace handforge::estimator {

// Per-frame hand segmentation from depth alone: depth (m) in, the hand's depth (other pixels 0) out.
using Segmenter = std::function<cv::Mat1f(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera)>;

enum class SegmentationKind { kLabels, kBlob, kNone, kCustom };

struct HandSegmentation {
  SegmentationKind kind = SegmentationKind::kLabels;
  NearestBlobOptions blob;   // kBlob
  Segmenter custom;          // kCustom
  std::string custom_name;   // kCustom: what it is, for reports ("segmentation forest seg.hfm")

  // "labels", "blob", "none", or the path of a segmentation model file (written by
  // `handforge train --kind segmentation`), which is loaded as a kCustom segmenter. Throws Error
  // naming `what` (e.g. "--segment") otherwise.
  static HandSegmentation from_name(const std::string& name, const std::string& what);
  bool needs_labels() const { return kind == SegmentationKind::kLabels; }
  std::string describe() const;  // for reports: "ground-truth labels 1..16", ...
  void validate() const;         // throws Error (custom without a function, bad blob options)
  // depth_m: H x W, m; labels: H x W part labels (only read by kLabels; may be empty otherwise).
  cv::Mat1f apply(const cv::Mat1f& depth_m, const cv::Mat1b& labels, const render::CameraIntrinsics& camera) const;
};

}  // namespace handforge::estimator
