#pragma once
// Sensor noise models (DESIGN.md §5, thesis §1.2, §5.1-5.2, §4.2.2). Parameters only; the models
// themselves live beside this header. Every model is deterministic for a seed.
#include <cstdint>
#include <string>
#include <string_view>

namespace handforge::render {

enum class NoiseKind { kNone, kStructuredLight, kTimeOfFlight };

std::string_view noise_kind_name(NoiseKind kind);  // "none", "structured-light", "tof"
NoiseKind noise_kind_from_name(std::string_view name);  // throws Error on an unknown name

// Kinect v1 / Primesense class (Nguyen, Izadi & Lovell 2012; Khoshelham & Elberink 2012).
struct StructuredLightParams {
  double baseline_m = 0.075;           // emitter offset along +x from the camera centre
  double disparity_step_px = 1.0 / 8;  // disparity quantisation
  double sigma_base_m = 0.0012;        // sigma(z) = base + quad * (z - z0)^2
  double sigma_quad_m = 0.0019;        // per m^2
  double sigma_z0_m = 0.4;
  double lateral_jitter_px = 0.5;      // edge jitter (std dev of the boundary shift)
  double dot_spacing_px = 2.5;         // structures thinner than this may drop out
  double min_range_m = 0.4;
  double max_range_m = 4.0;
};

// Kinect v2 / Senz3D class time of flight (Lefloch et al. 2013; Sarbolandi et al. 2015).
struct TofParams {
  int supersample = 3;                 // rays per pixel side for flying pixels at edges
  double sigma_base_m = 0.0015;        // sigma(z) = base + lin * z + quad * z^2
  double sigma_lin_m = 0.0;
  double sigma_quad_m = 0.0015;
  double grazing_dropout_deg = 78.0;   // normals steeper than this to the ray drop out
  double min_range_m = 0.15;
  double max_range_m = 4.5;
};

struct NoiseModel {
  NoiseKind kind = NoiseKind::kNone;
  StructuredLightParams structured_light;
  TofParams tof;
};

}  // namespace handforge::render
