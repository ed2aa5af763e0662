#include "generator/sampling/shape_sampler.h"

namespace handforge::generator {

using namespace handforge::render;

void ShapeSamplerOptions::validate() const {
  check_range("shape.hand_length_m", hand_length_m, kHandLengthRange.min, kHandLengthRange.max, "m");
  check_range("shape.hand_width_m", hand_width_m, kHandWidthRange.min, kHandWidthRange.max, "m");
  check_range("shape.finger_length_delta_m", finger_length_delta_m, kFingerLengthDeltaRange.min,
              kFingerLengthDeltaRange.max, "m");
  check_range("shape.palm_delta_m", palm_delta_m, kPalmDeltaRange.min, kPalmDeltaRange.max, "m");
  check_value("shape.left_fraction", left_fraction, 0.0, 1.0);
}

HandShape draw_shape(const ShapeSamplerOptions& o, Rng& rng) {
  HandShape s;
  // The side is drawn first so that it does not depend on `vary`.
  s.side = rng.bernoulli(o.left_fraction) ? Side::kLeft : Side::kRight;
  if (!o.vary) return s;
  s.hand_length = rng.uniform(o.hand_length_m.min, o.hand_length_m.max);
  s.hand_width = rng.uniform(o.hand_width_m.min, o.hand_width_m.max);
  for (double& d : s.finger_length_delta)
    d = rng.uniform(o.finger_length_delta_m.min, o.finger_length_delta_m.max);
  s.palm_width_delta = rng.uniform(o.palm_delta_m.min, o.palm_delta_m.max);
  s.palm_height_delta = rng.uniform(o.palm_delta_m.min, o.palm_delta_m.max);
  return s;
}

HandShape sample_shape(const ShapeSamplerOptions& o, uint64_t run_seed, uint64_t index,
                       uint64_t stream) {
  Rng rng(stream_seed(run_seed, index, stream));
  return draw_shape(o, rng);
}

}  // namespace handforge::generator
