#include "generator/sampling/random.h"

#include <cmath>

namespace handforge::generator {

uint64_t Rng::below(uint64_t n) {
  if (n <= 1) return 0;
  // Accept x >= 2^64 mod n: the accepted range holds a whole number of copies of [0, n).
  const uint64_t reject_below = (0 - n) % n;
  uint64_t x = bits();
  while (x < reject_below) x = bits();
  return x % n;
}

double Rng::normal() {
  for (;;) {
    const double x = 2.0 * uniform01() - 1.0;
    const double y = 2.0 * uniform01() - 1.0;
    const double s = x * x + y * y;
    if (s > 0.0 && s < 1.0) return x * std::sqrt(-2.0 * std::log(s) / s);
  }
}

double Rng::truncated_normal(double mean, double sigma, double lo, double hi) {
  if (!(sigma > 0.0)) return std::fmin(std::fmax(mean, lo), hi);
  for (int k = 0; k < 32; ++k) {
    const double v = normal(mean, sigma);
    if (v >= lo && v <= hi) return v;
  }
  return uniform(lo, hi);
}

}  // namespace handforge::generator
