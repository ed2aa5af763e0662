#include "estimator/live/latency_histogram.h"

#include <algorithm>
#include <cmath>

namespace handforge::estimator {
namespace {

constexpr double kLowest = 1e-6;   // s: bin 0 holds everything up to 1 µs
constexpr double kHighest = 1e3;   // s: the last bin holds everything above
const double kLogStep = std::log(1.01);
const int kBins = static_cast<int>(std::ceil(std::log(kHighest / kLowest) / kLogStep)) + 2;

int bin_of(double s) {
  if (s <= kLowest) return 0;
  const int b = 1 + static_cast<int>(std::floor(std::log(s / kLowest) / kLogStep));
  return std::min(b, kBins - 1);
}
double upper_edge(int b) { return kLowest * std::exp(kLogStep * b); }

}  // namespace

LatencyHistogram::LatencyHistogram() : bins_(kBins, 0) {}

void LatencyHistogram::add(double seconds) {
  if (!(seconds > 0.0)) seconds = 0.0;  // also maps NaN to 0
  ++bins_[bin_of(seconds)];
  min_ = count_ ? std::min(min_, seconds) : seconds;
  max_ = std::max(max_, seconds);
  sum_ += seconds;
  ++count_;
}

double LatencyHistogram::quantile(double q) const {
  if (count_ == 0) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  const uint64_t rank = std::max<uint64_t>(1, static_cast<uint64_t>(std::ceil(q * static_cast<double>(count_))));
  uint64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen >= rank) return std::clamp(upper_edge(b), min_, max_);
  }
  return max_;
}

}  // namespace handforge::estimator
