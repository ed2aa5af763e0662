#pragma once
// The golden energy (thesis eq. 7.2, Oikonomidis et al. 2011, Sharp et al. 2015):
//   E(q) = sum_u min(|I(u) - R_q(u)|, tau),   tau = 100 mm,
// over the union of the bounding boxes of both silhouettes (observed I > 0, rendered R > 0).
// Missing depth (0) counts as far: a pixel where exactly one image has depth costs tau, a pixel
// where neither has depth costs nothing. Energies are in metres (sum of clamped depth errors).
#include <opencv2/core.hpp>

namespace handforge::render {

inline constexpr double kGoldenTau = 0.1;  // m, thesis §7.5.1

// Reference evaluation on two full images of the same size (depth in m, 0 = missing).
double golden_energy(const cv::Mat1f& observed, const cv::Mat1f& rendered, double tau = kGoldenTau);

// The observed frame prepared once for many hypotheses (PSO, HSO): its silhouette box and an
// integral image of its silhouette, so pixels outside a hypothesis' rendered region cost O(1).
class ObservedDepth {
 public:
  explicit ObservedDepth(const cv::Mat1f& depth);  // depth in m, 0 = missing; kept by reference
  const cv::Mat1f& depth() const { return depth_; }
  const cv::Rect& silhouette_box() const { return box_; }  // empty when there is no depth
  int silhouette_count(const cv::Rect& r) const;          // observed pixels with depth inside r

 private:
  cv::Mat1f depth_;
  cv::Mat1i integral_;  // (rows + 1) x (cols + 1)
  cv::Rect box_;
};

// Fast path: `rendered` holds the hypothesis only inside `region` (image coordinates, the
// hypothesis has no return outside it), e.g. the projected box of the posed mesh. Equals
// golden_energy(observed, full rendered image) exactly up to summation order.
double golden_energy(const ObservedDepth& observed, const cv::Mat1f& rendered, const cv::Rect& region,
                     double tau = kGoldenTau);

}  // namespace handforge::render
