#pragma once
// Ground-truth hand segmentation from a part-label map: the depth of hand pixels (labels 1..16,
// palm and fingers; docs/design.md §4 "Parts") and 0 elsewhere (background 0, forearm 17, scene 18).
// This is the "segmented hand" input of the thesis' baselines (§6.3: "a depth image I of a
// segmented hand"); the segmentation forest (segmentation_forest.h) produces the same from depth
// alone.
#include <opencv2/core.hpp>

namespace handforge::estimator {

inline bool is_hand_label(int label) { return label >= 1 && label <= 16; }

// depth_m: H x W, m; labels: H x W. Pixels with depth but no hand label become 0.
cv::Mat1f segment_by_labels(const cv::Mat1f& depth_m, const cv::Mat1b& labels);

}  // namespace handforge::estimator
