#pragma once
// std::round without its libm call: on baseline x86-64 (no SSE4.1 roundsd) std::round is a function
// call, and the per-pixel loops of the noise models and the depth PNG writer round every pixel
// (docs/PERFORMANCE.md, generation profile). Same result as std::round for every double.
#include <cmath>
#include <cstdint>

namespace handforge {

// Nearest integer, halfway cases away from zero; NaN, infinities and |x| >= 2^52 (already integers)
// are returned unchanged, and the sign of a zero result is the sign of x, as std::round.
inline double round_half_away(double x) {
  if (!(std::abs(x) < 4503599627370496.0)) return x;
  const double t = static_cast<double>(static_cast<int64_t>(x));  // toward zero, exact below 2^52
  const double f = x - t;  // exact: the fractional part of x
  const double r = f >= 0.5 ? t + 1.0 : (f <= -0.5 ? t - 1.0 : t);
  return std::copysign(r, x);
}

// floor and ceil to int without a libm call (the same reason), of x clamped to [-1e6, 1e6] first
// so that the conversion cannot overflow: for pixel indices, where any value beyond an image is as
// good as far. NaN is not accepted.
template <typename Real>
inline int clamped_floor(Real x) {
  x = x < Real(-1e6) ? Real(-1e6) : (x > Real(1e6) ? Real(1e6) : x);
  const int i = static_cast<int>(x);
  return i - (x < static_cast<Real>(i));
}
template <typename Real>
inline int clamped_ceil(Real x) {
  return -clamped_floor(-x);
}

}  // namespace handforge
