#include "estimator/training/label_segmentation.h"

#include "core/error.h"

namespace handforge::estimator {

cv::Mat1f segment_by_labels(const cv::Mat1f& depth_m, const cv::Mat1b& labels) {
  if (depth_m.size() != labels.size())
    throw Error("segment_by_labels: depth " + std::to_string(depth_m.cols) + "x" + std::to_string(depth_m.rows) +
                ", labels " + std::to_string(labels.cols) + "x" + std::to_string(labels.rows));
  cv::Mat1f out(depth_m.size(), 0.0f);
  for (int v = 0; v < depth_m.rows; ++v)
    for (int u = 0; u < depth_m.cols; ++u)
      if (is_hand_label(labels(v, u))) out(v, u) = depth_m(v, u);
  return out;
}

}  // namespace handforge::estimator
