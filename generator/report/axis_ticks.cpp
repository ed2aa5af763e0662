#include "generator/report/axis_ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace handforge::generator {

namespace {

// The "nice" number near x: 1, 2, 5 or 10 times a power of ten (rounded, as Heckbert's nicenum).
double nice_number(double x) {
  const double exponent = std::floor(std::log10(x));
  const double fraction = x / std::pow(10.0, exponent);
  const double nice = fraction < 1.5 ? 1.0 : fraction < 3.0 ? 2.0 : fraction < 7.0 ? 5.0 : 10.0;
  return nice * std::pow(10.0, exponent);
}

}  // namespace

AxisTicks nice_ticks(double lo, double hi, int target, bool widen) {
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(lo))) {
    const double pad = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= pad;
    hi += pad;
  }
  AxisTicks t;
  t.step = nice_number((hi - lo) / std::max(1, target - 1));
  const double first = std::floor(lo / t.step) * t.step;
  const double last = std::ceil(hi / t.step) * t.step;
  t.min = widen ? first : lo;
  t.max = widen ? last : hi;
  // Tick k is computed as first + k * step (not by accumulation) so that labels do not drift.
  const double eps = 1e-9 * t.step;
  for (int k = 0;; ++k) {
    const double v = first + k * t.step;
    if (v > t.max + eps) break;
    if (v >= t.min - eps) t.values.push_back(std::abs(v) < eps ? 0.0 : v);
  }
  return t;
}

std::string format_tick(double value, double step) {
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 6);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string s = buffer;
  // "-0" / "-0.00" are a rounding artefact of a value that is zero at this precision.
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

}  // namespace handforge::generator
