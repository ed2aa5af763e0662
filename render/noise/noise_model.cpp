#include "render/noise/noise_model.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/number_text.h"

namespace handforge::render {

namespace {

// Every check is "finite and within [lo, hi]"; the message names the field, the value and the range.
void check_range(const std::string& field, double value, double lo, double hi, const char* unit) {
  if (!std::isfinite(value) || value < lo || value > hi)
    throw Error(field + ": " + number_text(value) + ", expected a finite value in [" + number_text(lo) + ", " +
                number_text(hi) + "] " + unit);
}

void check_working_range(const std::string& prefix, double min_m, double max_m) {
  check_range(prefix + "min_range_m", min_m, 0.0, 100.0, "m");
  check_range(prefix + "max_range_m", max_m, 0.0, 100.0, "m");
  if (!(max_m > min_m))
    throw Error(prefix + "max_range_m: " + number_text(max_m) + ", expected > min_range_m (" +
                number_text(min_m) + ")");
}

}  // namespace

std::string_view noise_kind_name(NoiseKind kind) {
  switch (kind) {
    case NoiseKind::kNone: return "none";
    case NoiseKind::kStructuredLight: return "structured-light";
    case NoiseKind::kTimeOfFlight: return "tof";
  }
  throw Error("noise kind: " + std::to_string(static_cast<int>(kind)) +
              ", expected none, structured-light or tof");
}

NoiseKind noise_kind_from_name(std::string_view name) {
  for (NoiseKind kind : {NoiseKind::kNone, NoiseKind::kStructuredLight, NoiseKind::kTimeOfFlight})
    if (noise_kind_name(kind) == name) return kind;
  throw Error("noise: '" + std::string(name) + "', expected one of none, structured-light, tof");
}

void StructuredLightParams::validate() const {
  const std::string p = "structured_light.";
  // A zero baseline would make disparity zero everywhere: the model is undefined, not noise-free.
  check_range(p + "baseline_m", baseline_m, 1e-4, 10.0, "m");
  check_range(p + "disparity_focal_px", disparity_focal_px, 1.0, 1e5, "pixels");
  check_range(p + "disparity_step_px", disparity_step_px, 0.0, 16.0, "pixels");
  check_range(p + "sigma_base_m", sigma_base_m, 0.0, 1.0, "m");
  check_range(p + "sigma_quad_m", sigma_quad_m, 0.0, 1.0, "m per m^2");
  check_range(p + "sigma_z0_m", sigma_z0_m, 0.0, 100.0, "m");
  check_range(p + "lateral_jitter_px", lateral_jitter_px, 0.0, 16.0, "pixels");
  check_range(p + "dot_spacing_px", dot_spacing_px, 0.0, 32.0, "pixels");
  check_range(p + "thin_dropout_probability", thin_dropout_probability, 0.0, 1.0, "");
  check_range(p + "edge_jump_m", edge_jump_m, 1e-6, 10.0, "m");
  check_working_range(p, min_range_m, max_range_m);
}

void TofParams::validate() const {
  const std::string p = "tof.";
  if (supersample < 1 || supersample > 16)
    throw Error(p + "supersample: " + std::to_string(supersample) + ", expected 1..16 rays per side");
  check_range(p + "min_return_fraction", min_return_fraction, 0.0, 1.0, "");
  check_range(p + "sigma_base_m", sigma_base_m, 0.0, 1.0, "m");
  check_range(p + "sigma_lin_m", sigma_lin_m, 0.0, 1.0, "m per m");
  check_range(p + "sigma_quad_m", sigma_quad_m, 0.0, 1.0, "m per m^2");
  check_range(p + "grazing_dropout_deg", grazing_dropout_deg, 0.0, 90.0, "degrees");
  check_range(p + "edge_jump_m", edge_jump_m, 1e-6, 10.0, "m");
  check_working_range(p, min_range_m, max_range_m);
}

void NoiseModel::validate() const {
  switch (kind) {
    case NoiseKind::kNone: return;
    case NoiseKind::kStructuredLight: structured_light.validate(); return;
    case NoiseKind::kTimeOfFlight: tof.validate(); return;
  }
  noise_kind_name(kind);  // throws for a value outside the enum
}

NoiseInputs NoiseModel::needs() const {
  switch (kind) {
    case NoiseKind::kNone: return {};
    case NoiseKind::kStructuredLight: return {.normals = false, .scene = true, .occluder_extents = true};
    // supersample 1 has no sub-rays: a pixel's only one is its own ray, already in the depth.
    case NoiseKind::kTimeOfFlight:
      return {.normals = true, .scene = tof.supersample > 1, .occluder_extents = false};
  }
  noise_kind_name(kind);  // throws for a value outside the enum
  return {};
}

}  // namespace handforge::render
