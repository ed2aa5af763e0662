#pragma once
// Streaming summaries of a sequence of numbers, for reports over datasets of any size (memory does
// not grow with the number of values): count / mean / standard deviation / min / max (Welford's
// update, numerically stable), and a fixed-bin histogram that also counts values outside its range.
// Values are added in a fixed order by the callers, so the results are deterministic.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace handforge {

struct RunningStats {
  uint64_t count = 0;
  double mean = 0.0;
  double m2 = 0.0;     // sum of squared deviations from the mean (Welford)
  double min = 0.0, max = 0.0;  // valid when count > 0

  void add(double value);  // NaN values are ignored
  double variance() const { return count > 1 ? m2 / static_cast<double>(count) : 0.0; }  // population
  double stddev() const;
};

struct Histogram {
  double lo = 0.0, hi = 1.0;     // range [lo, hi), split into bins.size() equal bins
  std::vector<uint64_t> bins;
  uint64_t below = 0, above = 0; // values < lo, >= hi (hi itself goes to the last bin)

  Histogram() = default;
  Histogram(double lo_, double hi_, int bin_count);  // bin_count >= 1, lo < hi
  void add(double value, uint64_t weight = 1);       // NaN values are ignored
  double bin_width() const { return (hi - lo) / static_cast<double>(bins.size()); }
  double bin_lo(size_t i) const { return lo + bin_width() * static_cast<double>(i); }
  uint64_t total() const;                            // in-range values
  size_t occupied() const;                           // bins with at least one value
};

// {"count", "mean", "std", "min", "max"} (min / max / mean null when count is 0).
nlohmann::json to_json(const RunningStats& s);
// {"lo", "hi", "bin_width", "bins": [...], "below", "above"}.
nlohmann::json to_json(const Histogram& h);

}  // namespace handforge
