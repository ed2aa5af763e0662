#pragma once
// Percentiles of per-frame latencies over a stream of any length with flat memory: durations are
// counted in logarithmic bins 1% wide from 1 µs to 1000 s (about 2100 counters), so a percentile
// is exact to within 1% of its value. Exact min, max and mean are kept as well.
#include <cstdint>
#include <vector>

namespace handforge::estimator {

class LatencyHistogram {
 public:
  LatencyHistogram();
  void add(double seconds);  // negative values count as 0
  uint64_t count() const { return count_; }
  // The q-quantile (0 <= q <= 1) in seconds: the upper edge of the bin holding the ceil(q n)-th
  // smallest sample, clamped to [min, max]; 0 when empty.
  double quantile(double q) const;
  double mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  double min() const { return count_ ? min_ : 0.0; }
  double max() const { return max_; }

 private:
  std::vector<uint64_t> bins_;
  uint64_t count_ = 0;
  double sum_ = 0.0, min_ = 0.0, max_ = 0.0;
};

}  // namespace handforge::estimator
