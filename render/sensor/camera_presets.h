#pragma once
// Named depth-sensor presets (docs/design.md §5): intrinsics of the depth stream, the sensor's noise
// model and its working range. Dataset presets (icvl, nyu, msra, hands2017) carry the intrinsics published with
// those datasets, so rendered frames line up with their label files; sensor presets carry typical
// factory values of one device class (individual units differ by a few pixels: calibrate for
// exactness and pass explicit intrinsics, which override any preset).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "render/camera/camera.h"
#include "render/noise/noise_model.h"

namespace handforge::render {

struct CameraPreset {
  std::string name;         // e.g. "kinect-v2"
  std::string description;  // sensor and where the numbers come from
  CameraIntrinsics intrinsics;
  NoiseModel noise;         // kind + parameters (baseline, noise curve, range) of the sensor class
  double min_range_m;       // working range of the depth stream, m (depth z, not radial range)
  double max_range_m;
};

// All presets, in a fixed order (datasets first, then sensors).
const std::vector<CameraPreset>& camera_presets();
// The preset of that name; throws Error listing the known names on an unknown one.
const CameraPreset& camera_preset(std::string_view name);

// Explicit intrinsics given by a user; each set field replaces the preset's value.
struct IntrinsicsOverrides {
  std::optional<int> width, height;              // pixels
  std::optional<double> fx, fy, cx, cy;          // pixels
  bool any() const { return width || height || fx || fy || cx || cy; }
};

// `base` with the given fields replaced, validated (throws Error naming the bad field). Changing
// only the size keeps the focal lengths and principal point: pass cx / cy too when the new size is a
// resampling rather than a crop.
CameraIntrinsics apply_overrides(const CameraIntrinsics& base, const IntrinsicsOverrides& overrides);

}  // namespace handforge::render
