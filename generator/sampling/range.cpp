#include "generator/sampling/range.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace handforge::generator {

void check_range(const std::string& field, const Range& r, double lo, double hi,
                 const std::string& unit) {
  const std::string u = unit.empty() ? "" : " " + unit;
  std::ostringstream s;
  s << field << " = [" << r.min << ", " << r.max << "]" << u << ": ";
  if (!std::isfinite(r.min) || !std::isfinite(r.max)) {
    s << "expected finite bounds";
    throw Error(s.str());
  }
  if (r.min > r.max) {
    s << "min > max, expected min <= max";
    throw Error(s.str());
  }
  if (r.min < lo || r.max > hi) {
    s << "expected a range within [" << lo << ", " << hi << "]" << u;
    throw Error(s.str());
  }
}

void check_value(const std::string& field, double value, double lo, double hi,
                 const std::string& unit) {
  if (std::isfinite(value) && value >= lo && value <= hi) return;
  const std::string u = unit.empty() ? "" : " " + unit;
  std::ostringstream s;
  s << field << " = " << value << u << ": expected a value in [" << lo << ", " << hi << "]" << u;
  throw Error(s.str());
}

}  // namespace handforge::generator
