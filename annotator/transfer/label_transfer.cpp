#include "annotator/transfer/label_transfer.h"

#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "render/hand/skeleton.h"

namespace handforge::annotator {

void LabelTransferOptions::validate() const {
  if (!(max_distance_px > 0.0))
    throw Error("label transfer max_distance_px = " + std::to_string(max_distance_px) + ": expected > 0");
}

cv::Mat1b transfer_labels(const cv::Mat1b& rendered, const cv::Mat1b& foreground, const LabelTransferOptions& o,
                          LabelTransferStats* stats) {
  o.validate();
  if (rendered.size() != foreground.size())
    throw Error("label transfer: rendered labels " + std::to_string(rendered.cols) + "x" +
                std::to_string(rendered.rows) + " and foreground " + std::to_string(foreground.cols) + "x" +
                std::to_string(foreground.rows) + " differ in size");
  LabelTransferStats s;
  cv::Mat1b out(rendered.size(), uint8_t{0});
  auto is_hand = [](uint8_t l) { return l > 0 && l <= render::kPartCount; };
  // distanceTransform measures the distance to the nearest zero pixel: zeros at the rendered hand.
  cv::Mat1b not_hand(rendered.size(), uint8_t{255});
  bool any = false;
  for (int y = 0; y < rendered.rows; ++y)
    for (int x = 0; x < rendered.cols; ++x)
      if (is_hand(rendered(y, x))) not_hand(y, x) = 0, any = true;
  cv::Mat1f distance;
  cv::Mat1i nearest;
  std::vector<uint8_t> label_of;  // DIST_LABEL_PIXEL numbers each zero pixel 1.. in raster order
  if (any) {
    cv::distanceTransform(not_hand, distance, nearest, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
    label_of.push_back(0);
    for (int y = 0; y < rendered.rows; ++y)
      for (int x = 0; x < rendered.cols; ++x)
        if (!not_hand(y, x)) label_of.push_back(rendered(y, x));
  }
  for (int y = 0; y < rendered.rows; ++y)
    for (int x = 0; x < rendered.cols; ++x) {
      if (!foreground(y, x)) continue;
      ++s.foreground;
      if (is_hand(rendered(y, x))) {
        out(y, x) = rendered(y, x);
        ++s.inside;
      } else if (any && distance(y, x) <= o.max_distance_px) {
        out(y, x) = label_of.at(static_cast<size_t>(nearest(y, x)));
        ++s.nearest;
      } else {
        out(y, x) = o.unreached_label;
        ++s.unreached;
      }
    }
  if (stats) *stats = s;
  return out;
}

}  // namespace handforge::annotator
