#include "estimator/forest/mean_shift.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace handforge::estimator {

Eigen::Vector3f mean_shift_climb(const std::vector<WeightedPoint>& points, Eigen::Vector3f y, const MeanShiftOptions& o,
                                  float* density) {
  const float inv_b2 = 1.0f / (o.bandwidth_m * o.bandwidth_m);
  const float tol2 = o.tolerance_m * o.tolerance_m;
  float den = 0;
  for (int it = 0; it < o.max_iterations; ++it) {
    Eigen::Vector3f num = Eigen::Vector3f::Zero();
    den = 0;
    for (const auto& p : points) {
      const float k = p.weight * std::exp(-(y - p.xyz).squaredNorm() * inv_b2);
      num += k * p.xyz;
      den += k;
    }
    if (!(den > 0)) break;
    const Eigen::Vector3f next = num / den;
    const float step2 = (next - y).squaredNorm();
    y = next;
    if (step2 < tol2) break;
  }
  if (density) *density = den;
  return y;
}

std::vector<Mode> mean_shift_modes(const std::vector<WeightedPoint>& points, const MeanShiftOptions& o) {
  std::vector<Mode> modes;
  const size_t n = points.size();
  double total = 0;
  for (const auto& p : points) total += p.weight;
  if (n == 0 || !(total > 0)) return modes;

  const float inv_b2 = 1.0f / (o.bandwidth_m * o.bandwidth_m);
  const float merge2 = 0.25f * o.bandwidth_m * o.bandwidth_m;

  // Seeds spread evenly over the points sorted by weight (heaviest first, ties by index): the
  // heaviest point is always a seed, and equal weights do not crowd the seeds into one cluster.
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return points[a].weight > points[b].weight; });
  const size_t seeds = std::min<size_t>(n, static_cast<size_t>(std::max(1, o.max_seeds)));

  for (size_t s = 0; s < seeds; ++s) {
    float density = 0;
    const Eigen::Vector3f y = mean_shift_climb(points, points[order[s * n / seeds]].xyz, o, &density);
    bool merged = false;
    for (Mode& m : modes)
      if ((m.xyz - y).squaredNorm() < merge2) {
        merged = true;
        break;
      }
    if (merged || !(density > 0)) continue;
    Mode m;
    m.xyz = y;
    // Density at the converged point (one more pass: the loop's value was for the previous y).
    double d = 0, near = 0;
    for (const auto& p : points) {
      const float r2 = (y - p.xyz).squaredNorm();
      d += p.weight * std::exp(-r2 * inv_b2);
      if (r2 * inv_b2 <= 1.0f) near += p.weight;
    }
    m.density = static_cast<float>(d);
    m.support = static_cast<float>(near / total);
    modes.push_back(m);
  }
  std::stable_sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) { return a.density > b.density; });
  if (static_cast<int>(modes.size()) > o.max_modes) modes.resize(o.max_modes);
  return modes;
}

}  // namespace handforge::estimator
