#pragma once
// Hand shape per frame (docs/design.md §4 "Shape"; thesis §5.6.1: finger lengths +-5 mm, palm width / height
// +-1 cm per image; §1.2 / Lee et al. 2009: hand length 173.5-208 mm, width 72.1-97.3 mm). Every
// quantity is uniform in its range, independently; the ranges default to the foundation's
// (render/hand/shape.h) and may only be narrowed. Side: left with probability left_fraction.
#include <cstdint>

#include "generator/sampling/random.h"
#include "generator/sampling/range.h"
#include "render/hand/shape.h"

namespace handforge::generator {

struct ShapeSamplerOptions {
  bool vary = true;  // false: the reference hand (render::HandShape{}) on every frame
  Range hand_length_m{render::kHandLengthRange.min, render::kHandLengthRange.max};  // m
  Range hand_width_m{render::kHandWidthRange.min, render::kHandWidthRange.max};     // m
  Range finger_length_delta_m{render::kFingerLengthDeltaRange.min,
                              render::kFingerLengthDeltaRange.max};  // m, per finger
  Range palm_delta_m{render::kPalmDeltaRange.min, render::kPalmDeltaRange.max};  // m, width, height
  double left_fraction = 0.5;  // probability of a left hand, [0, 1] (applies when vary is false too)

  bool operator==(const ShapeSamplerOptions&) const = default;
  // Throws Error naming the field (shape.<field>) unless each range lies within the foundation's
  // range and left_fraction is in [0, 1].
  void validate() const;
};

render::HandShape draw_shape(const ShapeSamplerOptions& options, Rng& rng);
// The shape of frame `index`, from stream_seed(run_seed, index, stream).
render::HandShape sample_shape(const ShapeSamplerOptions& options, uint64_t run_seed,
                               uint64_t index, uint64_t stream = kStreamShape);

}  // namespace handforge::generator
