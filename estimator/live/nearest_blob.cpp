#include "estimator/live/nearest_blob.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "render/error.h"

namespace handforge::estimator {

void NearestBlobOptions::validate() const {
  if (!(band_m > 0.0) || !std::isfinite(band_m)) throw Error("segmentation band " + std::to_string(band_m) + " m, expected > 0");
  if (!(min_depth_m >= 0.0) || !(max_depth_m > min_depth_m) || !std::isfinite(max_depth_m))
    throw Error("segmentation depth range " + std::to_string(min_depth_m) + ".." + std::to_string(max_depth_m) +
                " m, expected 0 <= min < max");
  if (seed_pixels < 1) throw Error("segmentation seed_pixels " + std::to_string(seed_pixels) + ", expected >= 1");
  if (min_blob_pixels < 1)
    throw Error("segmentation min_blob_pixels " + std::to_string(min_blob_pixels) + ", expected >= 1");
}

cv::Mat1f segment_nearest_blob(const cv::Mat1f& depth_m, const NearestBlobOptions& o) {
  o.validate();
  cv::Mat1f out(depth_m.size(), 0.0f);
  // Robust near edge: the seed_pixels-th smallest depth in range (partial sort of the valid depths).
  std::vector<float> valid;
  valid.reserve(depth_m.total() / 4);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* row = depth_m[v];
    for (int u = 0; u < depth_m.cols; ++u)
      if (row[u] >= o.min_depth_m && row[u] <= o.max_depth_m) valid.push_back(row[u]);
  }
  if (valid.size() < static_cast<size_t>(std::max(o.seed_pixels, o.min_blob_pixels))) return out;
  std::nth_element(valid.begin(), valid.begin() + (o.seed_pixels - 1), valid.end());
  const float near = valid[o.seed_pixels - 1];
  const float far = static_cast<float>(near + o.band_m);

  cv::Mat1b band(depth_m.size(), uint8_t{0});
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* row = depth_m[v];
    uint8_t* b = band[v];
    for (int u = 0; u < depth_m.cols; ++u) b[u] = row[u] >= o.min_depth_m && row[u] <= far ? 255 : 0;
  }
  cv::Mat1i labels;
  const int n = cv::connectedComponents(band, labels, 8, CV_32S);
  // The blob to keep: most pixels at or in front of the near edge (the seeds), ties to the larger.
  std::vector<int> seeds(n, 0), sizes(n, 0);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* row = depth_m[v];
    const int* l = labels[v];
    for (int u = 0; u < depth_m.cols; ++u)
      if (l[u] > 0) {
        ++sizes[l[u]];
        if (row[u] <= near) ++seeds[l[u]];
      }
  }
  int best = 0;
  for (int k = 1; k < n; ++k)
    if (best == 0 || seeds[k] > seeds[best] || (seeds[k] == seeds[best] && sizes[k] > sizes[best])) best = k;
  if (best == 0 || sizes[best] < o.min_blob_pixels) return out;
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* row = depth_m[v];
    const int* l = labels[v];
    float* d = out[v];
    for (int u = 0; u < depth_m.cols; ++u)
      if (l[u] == best) d[u] = row[u];
  }
  return out;
}

}  // namespace handforge::estimator
