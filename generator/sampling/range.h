#pragma once
// A closed interval [min, max] of a sampling option, and its validation.
#include <string>

namespace handforge::generator {

struct Range {
  double min = 0.0;
  double max = 0.0;

  bool operator==(const Range&) const = default;
  double width() const { return max - min; }
  bool contains(double v) const { return v >= min && v <= max; }
};

// Throws Error "<field> = [min, max]: expected ..." unless both ends are finite, min <= max and
// the interval lies within [lo, hi].
void check_range(const std::string& field, const Range& r, double lo, double hi,
                 const std::string& unit = "");
// Throws Error unless lo <= value <= hi and value is finite.
void check_value(const std::string& field, double value, double lo, double hi,
                 const std::string& unit = "");

}  // namespace handforge::generator
