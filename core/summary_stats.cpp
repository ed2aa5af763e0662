#include "core/summary_stats.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace handforge {

void RunningStats::add(double value) {
  if (std::isnan(value)) return;
  ++count;
  if (count == 1) {
    min = max = mean = value;
    m2 = 0.0;
    return;
  }
  min = std::min(min, value);
  max = std::max(max, value);
  const double delta = value - mean;
  mean += delta / static_cast<double>(count);
  m2 += delta * (value - mean);
}

double RunningStats::stddev() const { return std::sqrt(variance()); }

Histogram::Histogram(double lo_, double hi_, int bin_count) : lo(lo_), hi(hi_) {
  if (bin_count < 1 || !(lo_ < hi_))
    throw Error("histogram: range [" + std::to_string(lo_) + ", " + std::to_string(hi_) + ") with " +
                std::to_string(bin_count) + " bins, expected lo < hi and at least one bin");
  bins.assign(static_cast<size_t>(bin_count), 0);
}

void Histogram::add(double value, uint64_t weight) {
  if (std::isnan(value) || bins.empty()) return;
  if (value < lo) {
    below += weight;
    return;
  }
  if (value > hi) {
    above += weight;
    return;
  }
  const auto i = static_cast<size_t>((value - lo) / bin_width());
  bins[std::min(i, bins.size() - 1)] += weight;
}

uint64_t Histogram::total() const {
  uint64_t t = 0;
  for (uint64_t b : bins) t += b;
  return t;
}

size_t Histogram::occupied() const {
  return static_cast<size_t>(std::count_if(bins.begin(), bins.end(), [](uint64_t b) { return b > 0; }));
}

nlohmann::json to_json(const RunningStats& s) {
  using nlohmann::json;
  const bool any = s.count > 0;
  return {{"count", s.count},
          {"mean", any ? json(s.mean) : json(nullptr)},
          {"std", any ? json(s.stddev()) : json(nullptr)},
          {"min", any ? json(s.min) : json(nullptr)},
          {"max", any ? json(s.max) : json(nullptr)}};
}

nlohmann::json to_json(const Histogram& h) {
  return {{"lo", h.lo}, {"hi", h.hi}, {"bin_width", h.bins.empty() ? 0.0 : h.bin_width()},
          {"bins", h.bins}, {"below", h.below}, {"above", h.above}};
}

}  // namespace handforge
