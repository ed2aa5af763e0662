#include "render/energy/golden_energy.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace handforge::render {
namespace {

cv::Rect bounding_box_of_depth(const cv::Mat1f& depth, const cv::Rect& within) {
  int x0 = within.x + within.width, y0 = within.y + within.height, x1 = within.x - 1, y1 = within.y - 1;
  for (int y = within.y; y < within.y + within.height; ++y) {
    const float* row = depth[y];
    for (int x = within.x; x < within.x + within.width; ++x)
      if (row[x] > 0.0f) {
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  }
  return x1 < x0 ? cv::Rect() : cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

cv::Rect unite(const cv::Rect& a, const cv::Rect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return a | b;
}

// Sums e(u) of eq. 7.2 with missing depth as far: clamped differences where both images have
// depth, plus a count of pixels where exactly one has, which cost tau each. Counting them apart
// keeps the sum exact (a disjoint pair of silhouettes costs exactly tau * pixels).
struct CostSum {
  double clamped = 0.0;
  long one_sided = 0;
  void add(float observed, float rendered, double tau) {
    const bool o = observed > 0.0f, r = rendered > 0.0f;
    if (o && r)
      clamped += std::min(std::abs(double(observed) - double(rendered)), tau);
    else
      one_sided += o != r;
  }
  double energy(double tau) const { return clamped + tau * double(one_sided); }
};

void check_depth(const cv::Mat1f& m, const char* what) {
  if (m.empty()) throw Error(std::string("golden energy: ") + what + " image is empty");
}

}  // namespace

double golden_energy(const cv::Mat1f& observed, const cv::Mat1f& rendered, double tau) {
  check_depth(observed, "observed");
  check_depth(rendered, "rendered");
  if (observed.size() != rendered.size())
    throw Error("golden energy: observed and rendered images differ in size");
  const cv::Rect all(0, 0, observed.cols, observed.rows);
  const cv::Rect box =
      unite(bounding_box_of_depth(observed, all), bounding_box_of_depth(rendered, all));
  CostSum sum;
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x) sum.add(observed(y, x), rendered(y, x), tau);
  return sum.energy(tau);
}

ObservedDepth::ObservedDepth(const cv::Mat1f& depth) : depth_(depth) {
  check_depth(depth, "observed");
  cv::Mat1b mask = depth > 0.0f;
  mask /= 255;
  cv::integral(mask, integral_, CV_32S);
  box_ = bounding_box_of_depth(depth, cv::Rect(0, 0, depth.cols, depth.rows));
}

int ObservedDepth::silhouette_count(const cv::Rect& r) const {
  const cv::Rect c = r & cv::Rect(0, 0, depth_.cols, depth_.rows);
  if (c.empty()) return 0;
  return integral_(c.y + c.height, c.x + c.width) - integral_(c.y, c.x + c.width) -
         integral_(c.y + c.height, c.x) + integral_(c.y, c.x);
}

double golden_energy(const ObservedDepth& observed, const cv::Mat1f& rendered, const cv::Rect& region_in,
                     double tau) {
  const cv::Mat1f& obs = observed.depth();
  if (rendered.size() != obs.size())
    throw Error("golden energy: observed and rendered images differ in size");
  const cv::Rect region = region_in & cv::Rect(0, 0, obs.cols, obs.rows);
  const cv::Rect box = unite(observed.silhouette_box(), bounding_box_of_depth(rendered, region));
  if (box.empty()) return 0.0;
  // Inside the rendered region: per pixel. Outside it (R = 0): tau per observed pixel, counted
  // with the integral image.
  const cv::Rect inner = box & region;
  CostSum sum;
  for (int y = inner.y; y < inner.y + inner.height; ++y) {
    const float* o = obs[y];
    const float* r = rendered[y];
    for (int x = inner.x; x < inner.x + inner.width; ++x) sum.add(o[x], r[x], tau);
  }
  sum.one_sided += observed.silhouette_count(box) - observed.silhouette_count(inner);
  return sum.energy(tau);
}

}  // namespace handforge::render
