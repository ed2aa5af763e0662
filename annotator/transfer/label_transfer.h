#pragma once
// Part-label maps for real frames (docs/design.md §7 step 7): the fitted model's rendered part labels
// transferred to the real foreground pixels. A foreground pixel inside the rendered silhouette takes
// the rendered label there; one outside it (the fit is never pixel-exact: sensor edge noise, a finger
// a few pixels off) takes the label of the nearest rendered hand pixel (OpenCV's 5x5 chamfer distance
// transform with pixel labels: nearest within ~2% of the Euclidean distance), up to max_distance_px away; farther foreground pixels get
// `unreached_label` (0 by default: left unlabelled, so a bad fit does not paint distant blobs).
// Rendered pixels outside the foreground stay 0: the real frame says nothing is there.
//
// This stands in for the thesis' truncated-Gaussian clustering (§5.6.1: each foreground pixel
// assigned to one of 16 3-D truncated Gaussians at the joints): rendering the fitted model gives
// the part boundaries of the actual surface, where Gaussians with empirical variances only
// approximate them.
#include <cstdint>
#include <opencv2/core.hpp>

namespace handforge::annotator {

struct LabelTransferOptions {
  double max_distance_px = 40.0;  // farthest foreground pixel labelled from the nearest rendered one
  uint8_t unreached_label = 0;    // label of foreground pixels farther than that
  void validate() const;          // max_distance_px > 0
};

struct LabelTransferStats {
  int foreground = 0;  // foreground pixels
  int inside = 0;      // of which inside the rendered silhouette
  int nearest = 0;     // labelled from the nearest rendered pixel
  int unreached = 0;   // farther than max_distance_px
};

// rendered_labels: H x W part labels of the fitted model (0 = background; labels > 0 are the hand
// and forearm parts 1..17; scene labels (18+) count as background); foreground: H x W mask (non-zero
// = a real hand pixel). Returns H x W labels.
cv::Mat1b transfer_labels(const cv::Mat1b& rendered_labels, const cv::Mat1b& foreground,
                          const LabelTransferOptions& options = {}, LabelTransferStats* stats = nullptr);

}  // namespace handforge::annotator
