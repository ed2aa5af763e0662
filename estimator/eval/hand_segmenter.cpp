#include "estimator/eval/hand_segmenter.h"

#include <filesystem>
#include <memory>

#include "estimator/segmentation/label_segmentation.h"
#include "estimator/segmentation/segmentation_forest.h"
#include "render/error.h"

namespace handforge::estimator {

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
      return "nearest blob in a " + std::to_string(static_cast<int>(blob.band_m * 1000 + 0.5)) + " mm depth band";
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
    case SegmentationKind::kBlob: return segment_nearest_blob(depth_m, blob);
    case SegmentationKind::kNone: return depth_m;
    case SegmentationKind::kCustom: return custom(depth_m, camera);
  }
  return depth_m;
}

}  // namespace handforge::estimator
