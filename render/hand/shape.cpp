#include "render/hand/shape.h"

#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"

namespace handforge::render {
namespace {

void check(const std::string& field, double value, ShapeRange range, double unit_to_mm = 1000.0) {
  if (!std::isfinite(value) || value < range.min - 1e-12 || value > range.max + 1e-12) {
    std::ostringstream s;
    s << "shape." << field << " = " << value << " m, expected " << range.min << " .. " << range.max
      << " m (" << range.min * unit_to_mm << " .. " << range.max * unit_to_mm << " mm)";
    throw Error(s.str());
  }
}

}  // namespace

void HandShape::validate() const {
  check("hand_length", hand_length, kHandLengthRange);
  check("hand_width", hand_width, kHandWidthRange);
  for (int f = 0; f < kFingerCount; ++f)
    check("finger_length_delta[" + std::string(finger_name(f)) + "]", finger_length_delta[f],
          kFingerLengthDeltaRange);
  check("palm_width_delta", palm_width_delta, kPalmDeltaRange);
  check("palm_height_delta", palm_height_delta, kPalmDeltaRange);
}

}  // namespace handforge::render
