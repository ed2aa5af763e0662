#pragma once
// Hand segmentation for live frames when no segmentation forest is given: the nearest connected
// blob in a depth band (the annotator's first step, DESIGN.md §7.1; the usual assumption of the
// ICVL / MSRA captures that the hand is the object closest to the camera). The near edge d0 is a
// robust minimum (the depth below which `seed_pixels` valid pixels lie, so isolated noise pixels do
// not set it); pixels in [d0, d0 + band] form blobs (8-connected); the blob holding the nearest
// seed pixels is kept. No wrist cut: the band depth bounds how much forearm remains.
#include <opencv2/core.hpp>

namespace handforge::estimator {

struct NearestBlobOptions {
  double band_m = 0.15;       // depth extent kept behind the nearest point; a hand is <= ~0.2 m deep
  double min_depth_m = 0.1;   // pixels nearer than this are ignored (sensor artefacts)
  double max_depth_m = 2.0;   // pixels farther than this are ignored (background)
  int seed_pixels = 30;       // robust minimum: d0 is the depth of the seed_pixels-th nearest pixel
  int min_blob_pixels = 50;   // a frame whose kept blob is smaller has no hand (all zero)
  void validate() const;      // throws Error naming the field
};

// depth_m: H x W, m, 0 = missing. Returns the depth with every pixel outside the kept blob set to
// 0 (same size; all zero when no blob is large enough).
cv::Mat1f segment_nearest_blob(const cv::Mat1f& depth_m, const NearestBlobOptions& options = {});

}  // namespace handforge::estimator
