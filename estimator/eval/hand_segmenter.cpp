#include "estimator/eval/hand_segmenter.h"

#include <filesystem>
#include <memory>

#include "core/error.h"
#include "estimator/segmentation/segmentation_forest.h"
#include "estimator/training/label_segmentation.h"

namespace handforge::estimator {

generator::SegmentationOptions HandSegmentation::live_blob_options() {
  generator::SegmentationOptions o;
  o.band_m = 0.15;
  o.max_depth_m = 2.0;
  o.forearm_keep_m = 0.0;
  o.hint_margin_m = 0.03;
  o.fill_holes_px = 0;
  return o;
}

HandSegmentation HandSegmentation::from_name(const std::string& name, const std::string& what) {
  HandSegmentation s;
  if (name == "labels") s.kind = SegmentationKind::kLabels;
  else if (name == "blob") s.kind = SegmentationKind::kBlob;
  else if (name == "none") s.kind = SegmentationKind::kNone;
  else if (std::error_code ec; std::filesystem::is_regular_file(name, ec)) {
    // Shared: the segmenter is const and thread-safe, and the function may be copied.
    const std::shared_ptr<HandSegmenter> forest = load_segmenter(name);
    s.kind = SegmentationKind::kCustom;
    s.custom = [forest](const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) {
      return forest->segment(depth_m, camera);
    };
    s.custom_name = "segmentation forest " + name;
  } else {
    throw Error(what + " '" + name + "': unknown, expected labels, blob, none or a segmentation model file");
  }
  return s;
}

std::string HandSegmentation::describe() const {
  switch (kind) {
    case SegmentationKind::kLabels: return "ground-truth part labels 1..16";
    case SegmentationKind::kBlob:
      return "nearest blob in a " + std::to_string(static_cast<int>(blob.band_m * 1000 + 0.5)) + " mm depth band" +
             (blob.wrist_cut == generator::WristCut::kOff
                  ? std::string(", no wrist cut")
                  : ", wrist cut " + std::to_string(static_cast<int>(blob.hand_extent_m * 1000 + 0.5)) +
                        " mm from the hand end" + (refine_blob ? ", refined by the estimate" : ""));
    case SegmentationKind::kNone: return "none (frames used as given)";
    case SegmentationKind::kCustom: return custom_name.empty() ? "custom" : custom_name;
  }
  return "?";
}

void HandSegmentation::validate() const {
  if (kind == SegmentationKind::kCustom && !custom) throw Error("segmentation: custom without a segmenter");
  if (kind == SegmentationKind::kBlob) blob.validate();
}

cv::Mat1f HandSegmentation::apply(const cv::Mat1f& depth_m, const cv::Mat1b& labels,
                                  const render::CameraIntrinsics& camera) const {
  switch (kind) {
    case SegmentationKind::kLabels:
      if (labels.empty()) throw Error("segmentation by labels: the frame has no label map (use --segment blob)");
      return segment_by_labels(depth_m, labels);
    case SegmentationKind::kBlob: return generator::segment_hand(depth_m, camera, blob).depth;
    case SegmentationKind::kNone: return depth_m;
    case SegmentationKind::kCustom: return custom(depth_m, camera);
  }
  return depth_m;
}

SegmentedEstimate HandSegmentation::segment_and_estimate(const Estimator& estimator, const cv::Mat1f& depth_m,
                                                         const cv::Mat1b& labels,
                                                         const render::CameraIntrinsics& camera) const {
  SegmentedEstimate out;
  out.segmented = apply(depth_m, labels, camera);
  out.estimate = estimator.estimate(out.segmented, camera);
  if (kind != SegmentationKind::kBlob || blob.wrist_cut == generator::WristCut::kOff || !refine_blob ||
      !out.estimate.found)
    return out;
  // An estimate without a hand's geometry (wrist on its MCPs: a degenerate or collapsed estimate)
  // would put the cut plane through the hand; the axis cut stays then. Wrist to MCPs is ~8-10 cm.
  Eigen::Vector3d mcps = Eigen::Vector3d::Zero();
  for (int f = 0; f < render::kFingerCount; ++f)
    if (f != render::kThumb) mcps += out.estimate.xyz_m[render::finger_root_joint(f)] / 4.0;
  if ((mcps - out.estimate.xyz_m[render::kWrist]).norm() < 0.03) return out;
  generator::SegmentationHints hints;
  for (int j = 0; j < render::kJointCount; ++j) hints.joints[j] = out.estimate.xyz_m[j];
  cv::Mat1f refined = generator::segment_hand(depth_m, camera, blob, hints).depth;
  if (cv::countNonZero(refined) == 0) return out;
  JointEstimate again = estimator.estimate(refined, camera);
  if (!again.found) return out;
  out.segmented = std::move(refined);
  out.estimate = again;
  return out;
}

}  // namespace handforge::estimator
