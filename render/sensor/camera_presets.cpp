#include "render/sensor/camera_presets.h"

#include "core/error.h"

namespace handforge::render {

namespace {

// Structured-light (and active-stereo) model with the sensor's baseline and working range; the
// axial noise curve defaults to the Kinect v1 fit of Nguyen, Izadi & Lovell 2012 (noise_model.h).
// `focal_px` is the focal length the disparity is measured at (the sensor's own IR camera, not the
// depth stream's resampled one); 0 keeps the Kinect v1 default of noise_model.h.
NoiseModel structured_light(double baseline_m, double min_range_m, double max_range_m,
                            double focal_px = 0.0) {
  NoiseModel n;
  n.kind = NoiseKind::kStructuredLight;
  n.structured_light.baseline_m = baseline_m;
  if (focal_px > 0.0) n.structured_light.disparity_focal_px = focal_px;
  n.structured_light.min_range_m = min_range_m;
  n.structured_light.max_range_m = max_range_m;
  return n;
}

// Active stereo (RealSense D4xx): depth from disparity like structured light, but the depth error of
// stereo matching grows as z^2 * subpixel / (f * baseline) (Intel, "Tuning depth cameras for best
// performance", 2019: subpixel RMS about 0.08 px). Expressed in the sigma(z) = base + quad (z - z0)^2
// form of StructuredLightParams with z0 = 0.
NoiseModel active_stereo(double baseline_m, double focal_px, double min_range_m, double max_range_m) {
  NoiseModel n = structured_light(baseline_m, min_range_m, max_range_m, focal_px);
  constexpr double kSubpixelRms = 0.08;  // px
  n.structured_light.sigma_base_m = 0.0005;
  n.structured_light.sigma_z0_m = 0.0;
  n.structured_light.sigma_quad_m = kSubpixelRms / (focal_px * baseline_m);
  // D4xx report disparity in 1/32 px steps (librealsense "disparity shift" documentation).
  n.structured_light.disparity_step_px = 1.0 / 32;
  return n;
}

// Time of flight with the sensor's working range. Kinect v2 / Azure Kinect keep the Kinect v2 noise
// curve of noise_model.h. The Creative Interactive Gesture Camera / Senz3D class has no published
// noise curve; its depth is visibly noisier than the Kinect v2's, so it gets about twice the
// Kinect v2 sigma at hand distance (sigma(0.5 m) = 4.5 mm): an estimate; fit it to real captures for
// exactness.
NoiseModel time_of_flight(double min_range_m, double max_range_m, double sigma_base_m,
                          double sigma_quad_m) {
  NoiseModel n;
  n.kind = NoiseKind::kTimeOfFlight;
  n.tof.min_range_m = min_range_m;
  n.tof.max_range_m = max_range_m;
  n.tof.sigma_base_m = sigma_base_m;
  n.tof.sigma_quad_m = sigma_quad_m;
  return n;
}

CameraPreset preset(std::string name, std::string description, CameraIntrinsics k, NoiseModel noise) {
  const double lo = noise.kind == NoiseKind::kTimeOfFlight ? noise.tof.min_range_m
                                                           : noise.structured_light.min_range_m;
  const double hi = noise.kind == NoiseKind::kTimeOfFlight ? noise.tof.max_range_m
                                                           : noise.structured_light.max_range_m;
  return {std::move(name), std::move(description), k, noise, lo, hi};
}

std::vector<CameraPreset> make_presets() {
  std::vector<CameraPreset> p;
  // --- datasets: the intrinsics published with the label files ---
  p.push_back(preset("icvl",
                     "ICVL hand posture dataset v2 (Tang et al. 2014), 320x240; time-of-flight noise "
                     "of its Creative Interactive Gesture Camera (thesis 4.1.2; ICVL v1 used a "
                     "Primesense Carmine: use --noise structured-light for that)",
                     {320, 240, 240.99, 240.96, 160.0, 120.0},
                     time_of_flight(0.15, 1.0, 0.003, 0.006)));
  p.push_back(preset("nyu", "NYU hand pose dataset (Tompson et al. 2014), Kinect v1 at 640x480",
                     {640, 480, 588.03, 587.07, 320.0, 240.0}, structured_light(0.075, 0.5, 4.0)));
  p.push_back(preset("msra",
                     "MSRA hand gesture dataset (Sun et al. 2015), Creative Interactive Gesture Camera "
                     "time of flight at 320x240",
                     {320, 240, 241.42, 241.42, 160.0, 120.0},
                     time_of_flight(0.15, 1.0, 0.003, 0.006)));
  p.push_back(preset("hands2017",
                     "HANDS 2017 challenge / BigHand2.2M (Yuan et al. 2017), Intel RealSense SR300 at "
                     "640x480 with the intrinsics published with the challenge data; the sr300 noise",
                     {640, 480, 475.065948, 475.065857, 315.944855, 245.287079},
                     structured_light(0.047, 0.2, 1.5, 475.0)));
  // --- sensors: typical factory values of the class ---
  p.push_back(preset("primesense",
                     "Primesense Carmine 1.09 short-range structured light, 640x480, f 570.3, "
                     "75 mm baseline, 0.35-1.4 m",
                     {640, 480, 570.3, 570.3, 320.0, 240.0}, structured_light(0.075, 0.35, 1.4)));
  p.push_back(preset("kinect-v1",
                     "Microsoft Kinect v1 (Primesense PS1080) structured light, 640x480, f 570.3, "
                     "75 mm baseline, 0.5-4.0 m (Khoshelham & Elberink 2012)",
                     {640, 480, 570.3, 570.3, 320.0, 240.0}, structured_light(0.075, 0.5, 4.0)));
  p.push_back(preset("xtion",
                     "Asus Xtion Pro Live (Primesense PS1080) structured light, 640x480, f 570.3, "
                     "75 mm baseline, 0.8-3.5 m (vendor specification)",
                     {640, 480, 570.3, 570.3, 320.0, 240.0}, structured_light(0.075, 0.8, 3.5)));
  p.push_back(preset("kinect-v2",
                     "Microsoft Kinect v2 time of flight, 512x424, f 365.5 (libfreenect2 default "
                     "parameters), 0.5-4.5 m (Sarbolandi et al. 2015)",
                     {512, 424, 365.456, 365.456, 254.878, 205.395},
                     time_of_flight(0.5, 4.5, 0.0015, 0.0015)));
  p.push_back(preset("sr300",
                     "Intel RealSense SR300 coded light (treated as structured light), 640x480, "
                     "68x54 deg field of view (f 475), 0.2-1.5 m (librealsense camera_specs)",
                     {640, 480, 475.0, 475.0, 320.0, 240.0}, structured_light(0.047, 0.2, 1.5, 475.0)));
  p.push_back(preset("d415",
                     "Intel RealSense D415 active stereo, 640x480 (f 600), 55 mm baseline, 0.3-10 m",
                     {640, 480, 600.0, 600.0, 320.0, 240.0}, active_stereo(0.055, 600.0, 0.3, 10.0)));
  p.push_back(preset("d435",
                     "Intel RealSense D435 active stereo, 640x480 (f 385), 50 mm baseline, 0.2-10 m",
                     {640, 480, 385.0, 385.0, 320.0, 240.0}, active_stereo(0.050, 385.0, 0.2, 10.0)));
  p.push_back(preset("senz3d",
                     "Creative Senz3D (DepthSense 325) time of flight, 320x240, 74 deg horizontal "
                     "field of view (f 224.5), 0.15-1.0 m",
                     {320, 240, 224.5, 224.5, 160.0, 120.0}, time_of_flight(0.15, 1.0, 0.003, 0.006)));
  p.push_back(preset("azure-kinect-nfov",
                     "Microsoft Azure Kinect NFOV unbinned time of flight, 640x576, f 504, "
                     "0.5-3.86 m (vendor specification)",
                     {640, 576, 504.0, 504.0, 320.0, 288.0}, time_of_flight(0.5, 3.86, 0.0015, 0.0015)));
  for (const CameraPreset& c : p) c.intrinsics.validate();
  return p;
}

}  // namespace

const std::vector<CameraPreset>& camera_presets() {
  static const std::vector<CameraPreset> presets = make_presets();
  return presets;
}

const CameraPreset& camera_preset(std::string_view name) {
  for (const CameraPreset& p : camera_presets())
    if (p.name == name) return p;
  std::string known;
  for (const CameraPreset& p : camera_presets()) known += (known.empty() ? "" : ", ") + p.name;
  throw Error("camera preset '" + std::string(name) + "': unknown, expected one of " + known);
}

CameraIntrinsics apply_overrides(const CameraIntrinsics& base, const IntrinsicsOverrides& o) {
  CameraIntrinsics k = base;
  if (o.width) k.width = *o.width;
  if (o.height) k.height = *o.height;
  if (o.fx) k.fx = *o.fx;
  if (o.fy) k.fy = *o.fy;
  if (o.cx) k.cx = *o.cx;
  if (o.cy) k.cy = *o.cy;
  k.validate();
  return k;
}

}  // namespace handforge::render
