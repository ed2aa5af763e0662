#pragma once
// Round tick values for a numeric axis (Heckbert, "Nice numbers for graph labels", Graphics Gems
// 1990): steps of 1, 2 or 5 x 10^k, and tick labels with just enough decimals for that step.
#include <string>
#include <vector>

namespace handforge::generator {

struct AxisTicks {
  double min = 0.0, max = 1.0;   // the axis range (data units)
  double step = 0.2;             // distance between ticks
  std::vector<double> values;    // ticks within [min, max], ascending
};

// Ticks for data in [lo, hi] (lo <= hi, finite), about `target` of them. With `widen` the range
// grows to the enclosing ticks (auto-ranged axes); otherwise it stays [lo, hi] exactly (fixed
// ranges) and only ticks inside it are listed. A degenerate range (lo == hi) is widened by 1
// (or 10% of |lo|) on each side.
AxisTicks nice_ticks(double lo, double hi, int target, bool widen);

// The label of a tick: fixed-point with the decimals the step needs ("0.25", "100", "-5"), never "-0".
std::string format_tick(double value, double step);

}  // namespace handforge::generator
