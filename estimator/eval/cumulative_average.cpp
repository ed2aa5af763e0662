#include "estimator/eval/cumulative_average.h"

#include <string>

#include "core/error.h"

namespace handforge::estimator {

CumulativeAverage::CumulativeAverage(size_t capacity) : capacity_(capacity) {
  if (capacity_ < 2)
    throw Error("cumulative average: capacity " + std::to_string(capacity) + ", expected >= 2");
  points_.reserve(capacity_);
}

double CumulativeAverage::add(double error) {
  ++count_;
  const double t = static_cast<double>(count_);
  value_ = (error + (t - 1.0) * value_) / t;  // eq. 4.4
  if (count_ % stride_ == 0) {
    if (points_.size() == capacity_) {
      // Keep the points at multiples of the doubled stride: the curve stays evenly sampled.
      std::vector<CurvePoint> kept;
      kept.reserve(capacity_);
      for (const CurvePoint& p : points_)
        if (p.frame % (2 * stride_) == 0) kept.push_back(p);
      points_.swap(kept);
      stride_ *= 2;
    }
    if (count_ % stride_ == 0) points_.push_back({count_, value_});
  }
  return value_;
}

std::vector<CurvePoint> CumulativeAverage::curve() const {
  std::vector<CurvePoint> out = points_;
  if (count_ > 0 && (out.empty() || out.back().frame != count_)) out.push_back({count_, value_});
  return out;
}

}  // namespace handforge::estimator
