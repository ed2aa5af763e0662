#include "estimator/eval/fraction_within.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace handforge::estimator {

FractionWithin::FractionWithin(std::vector<double> thresholds_mm)
    : thresholds_(std::move(thresholds_mm)), within_(thresholds_.size(), 0) {
  if (thresholds_.empty()) throw Error("fraction within: no thresholds, expected at least one");
  for (size_t i = 0; i < thresholds_.size(); ++i) {
    if (!std::isfinite(thresholds_[i]) || thresholds_[i] < 0.0 ||
        (i > 0 && thresholds_[i] <= thresholds_[i - 1]))
      throw Error("fraction within: threshold " + std::to_string(i) + " = " +
                  std::to_string(thresholds_[i]) + " mm, expected finite, >= 0 and increasing");
  }
}

FractionWithin FractionWithin::integer_mm(int max_mm) {
  if (max_mm < 0) throw Error("fraction within: maximum threshold " + std::to_string(max_mm) + " mm, expected >= 0");
  std::vector<double> t(static_cast<size_t>(max_mm) + 1);
  for (int i = 0; i <= max_mm; ++i) t[i] = i;
  return FractionWithin(std::move(t));
}

void FractionWithin::add(double error_mm) {
  if (std::isnan(error_mm) || error_mm < 0.0)
    throw Error("fraction within: frame error " + std::to_string(error_mm) + " mm, expected >= 0");
  ++frames_;
  // Thresholds increase: every threshold from the first one >= error counts this frame (eq. 4.5).
  const auto first = std::lower_bound(thresholds_.begin(), thresholds_.end(), error_mm);
  for (auto i = static_cast<size_t>(first - thresholds_.begin()); i < thresholds_.size(); ++i) ++within_[i];
}

void FractionWithin::add_failure() { ++frames_; }

std::vector<double> FractionWithin::fractions() const {
  std::vector<double> f(thresholds_.size(), 0.0);
  if (frames_ == 0) return f;
  for (size_t i = 0; i < f.size(); ++i) f[i] = static_cast<double>(within_[i]) / static_cast<double>(frames_);
  return f;
}

}  // namespace handforge::estimator
