#pragma once
// Sensor noise models (docs/design.md §5, thesis §1.2, §5.1-5.2, §4.2.2). Parameters only; the models
// themselves live beside this header (structured_light.h, time_of_flight.h, apply_noise.h) and
// docs/noise.md gives every formula with its source. Every model is deterministic for a seed.
// Units: metres, pixels of the render camera unless a field says otherwise.
#include <cstdint>
#include <string>
#include <string_view>

namespace handforge::render {

enum class NoiseKind { kNone, kStructuredLight, kTimeOfFlight };

std::string_view noise_kind_name(NoiseKind kind);  // "none", "structured-light", "tof"
NoiseKind noise_kind_from_name(std::string_view name);  // throws Error on an unknown name

// Kinect v1 / Primesense class (Nguyen, Izadi & Lovell 2012; Khoshelham & Elberink 2012;
// Smisek et al. 2011; thesis §5.2 "Sensor noise": boundary shadows and thin-structure dropout).
struct StructuredLightParams {
  double baseline_m = 0.075;           // emitter offset along +x from the camera centre
  // Disparity is measured on the sensor's own IR image, whatever the render resolution: the
  // Kinect v1 IR camera at 640x480 has f ~ 585 px (calibrations of Khoshelham & Elberink 2012 and
  // Smisek et al. 2011). d = f * b / z is quantised to disparity_step_px of that image (1/8 px:
  // Konolige & Mihelich 2011). Other structured-light / active-stereo sensors: their own f.
  double disparity_focal_px = 585.0;
  double disparity_step_px = 1.0 / 8;  // disparity quantisation (0 = none)
  // Total axial standard deviation (Nguyen et al. 2012, fitted on a Kinect v1):
  // sigma(z) = base + quad * (z - z0)^2. It already contains the quantisation error, so the
  // Gaussian part gets the variance sigma^2 - q^2 / 12 (q: depth step at z), see docs/noise.md.
  double sigma_base_m = 0.0012;
  double sigma_quad_m = 0.0019;        // per m^2
  double sigma_z0_m = 0.4;
  double lateral_jitter_px = 0.5;      // edge jitter (std dev of the boundary shift), 0 = none
  double dot_spacing_px = 2.5;         // structures thinner than this may drop out, 0 = none
  double thin_dropout_probability = 0.8;  // per connected thin structure
  double edge_jump_m = 0.015;          // neighbour depth step that counts as an occluding edge
  double min_range_m = 0.4;
  double max_range_m = 4.0;

  void validate() const;  // throws Error naming the field (prefix "structured_light.")
};

// Kinect v2 / Senz3D class time of flight (Lefloch et al. 2013; Sarbolandi et al. 2015; the
// flying pixels of MSHD, thesis §4.2.2 / §5.2, Sharp et al. 2015).
struct TofParams {
  int supersample = 3;                 // rays per pixel side for flying pixels at edges (1..16)
  // false: an edge pixel casts only the sub-rays that face a neighbour across the edge and takes the
  // others from the surface through its neighbours (exact on planes, time_of_flight.h); true: casts
  // every sub-ray (the reference, ~2.5x the rays).
  bool cast_all_subrays = false;
  // A pixel needs returns from at least this fraction of its footprint to give a value (the
  // amplitude threshold of a real ToF camera): without it every silhouette would grow by a pixel.
  double min_return_fraction = 0.3;
  double sigma_base_m = 0.0015;        // sigma(z) = base + lin * z + quad * z^2
  double sigma_lin_m = 0.0;            // per m
  double sigma_quad_m = 0.0015;        // per m^2
  double grazing_dropout_deg = 78.0;   // normals steeper than this to the ray drop out
  double edge_jump_m = 0.015;          // neighbour depth step that counts as an edge
  double min_range_m = 0.15;
  double max_range_m = 4.5;

  void validate() const;  // throws Error naming the field (prefix "tof.")
};

// What a noise model reads from the render besides the clean depth (NoiseModel::needs). Callers
// render what it asks for; apply_noise refuses a frame that lacks a needed input.
struct NoiseInputs {
  bool normals = false;  // surface normals (RenderOptions::normals): time-of-flight grazing dropout
  // The scene the frame was rendered from, for rays beyond the image (SceneQuery::intersect):
  // structured-light emitter shadows, time-of-flight sub-rays at edges (supersample > 1).
  bool scene = false;
  // The scene's occluder_row_extent, which lets the emitter shadow test skip most of its rays
  // (HandRenderOptions::noise_queries makes the renderer know it). Speed only: the noise is the same.
  bool occluder_extents = false;
};

struct NoiseModel {
  NoiseKind kind = NoiseKind::kNone;
  StructuredLightParams structured_light;
  TofParams tof;

  void validate() const;       // validates the parameters of the selected kind
  NoiseInputs needs() const;   // what the selected kind reads from the render
};

}  // namespace handforge::render
