#pragma once
// Hand shape: the bone lengths of a reference adult hand, scaled per sample (docs/design.md §4).
// Ranges: overall length 173.5-208 mm and width 72.1-97.3 mm (Lee et al. 2009, thesis §1.2);
// per-finger length +-5 mm and palm width / height +-10 mm (thesis §5.6.1).
#include <array>

#include "render/hand/skeleton.h"

namespace handforge::render {

enum class Side { kRight, kLeft };

struct ShapeRange {
  double min;
  double max;
};
inline constexpr ShapeRange kHandLengthRange{0.1735, 0.208};   // m, wrist crease to middle tip
inline constexpr ShapeRange kHandWidthRange{0.0721, 0.0973};   // m, metacarpal breadth
inline constexpr ShapeRange kFingerLengthDeltaRange{-0.005, 0.005};  // m
inline constexpr ShapeRange kPalmDeltaRange{-0.010, 0.010};          // m
// The reference hand: the middle of the Lee et al. 2009 ranges.
inline constexpr double kReferenceHandLength = 0.19075;  // m
inline constexpr double kReferenceHandWidth = 0.0847;    // m

struct HandShape {
  double hand_length = kReferenceHandLength;            // m
  double hand_width = kReferenceHandWidth;              // m
  std::array<double, kFingerCount> finger_length_delta{};  // m, added to each finger's length
  double palm_width_delta = 0.0;                        // m, added to the MCP spread
  double palm_height_delta = 0.0;                       // m, added to wrist-to-MCP distances
  Side side = Side::kRight;

  bool operator==(const HandShape&) const = default;
  // Throws Error naming the field, its value and the allowed range.
  void validate() const;
};

}  // namespace handforge::render
