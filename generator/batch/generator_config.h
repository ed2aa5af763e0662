#pragma once
// A generator config file (docs/formats.md; examples in assets/configs/): everything that
// defines the frames of a run. The dataset's bytes are a function of this config only, so it is
// stored complete in dataset.json and its fingerprint identifies the run.
//   {"count": 1000,                      frames in the run, >= 0
//    "seed": 0,                          run seed: frame i = f(seed, i)
//    "camera": {"preset": "icvl",        camera preset (handforge cameras), or just "icvl"
//               "width": 320, "height": 240, "fx": ..., "fy": ..., "cx": ..., "cy": ...},
//                                        optional intrinsics overrides (px)
//    "noise": "preset",                  preset (the camera preset's model), none,
//                                        structured-light or tof (preset's parameters); or
//             {"kind": "tof", "tof": {"supersample": 2, ...}, "structured_light": {...}}:
//                                        the kind (as above) with some parameters replaced
//                                        (generator/dataset/noise_json.h names them, docs/noise.md)
//    "model": "",                        "" or "default": the parametric default hand; or a rig
//                                        file (glTF / FBX / Collada, as `render --model`; a path
//                                        as given, relative to the working directory like the
//                                        pose list's), rendered instead: right hands are the rig
//                                        as a right hand, left hands its mirror. A rig keeps its
//                                        own proportions, so it needs sampling.shape.vary false
//                                        (generate.h)
//    "output": {"format": "native",      native | webdataset
//               "exr": false,            also write exr/<id>.exr (native only)
//               "amodal": false,         also write the amodal part masks, amodal/<id>.png
//                                        (docs/formats.md); written to dataset.json only when true,
//                                        so that the runs before it keep their fingerprint
//               "frames_per_shard": 1000},  frames per tar (webdataset)
//    "sampling": {...}}                  generator/sampling/sampling_config.h
// Every key is optional (defaults above); unknown keys are errors.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "generator/dataset/dataset_info.h"
#include "generator/sampling/sampling_config.h"
#include "render/sensor/camera_presets.h"

namespace handforge::generator {

struct GeneratorConfig {
  int64_t count = 1000;
  uint64_t seed = 0;
  std::string camera = "icvl";
  render::IntrinsicsOverrides intrinsics;
  std::string noise = "preset";
  // Noise parameters replacing the kind's: {"tof": {...}, "structured_light": {...}} (object, may be empty).
  nlohmann::json noise_params = nlohmann::json::object();
  std::string model;  // "" / "default" or a rig file; see default_model()
  DatasetLayout format = DatasetLayout::kNative;
  bool exr = false;
  bool amodal = false;
  int frames_per_shard = 1000;
  SamplingConfig sampling;

  // Throws Error naming the field: count >= 0, a known camera preset and valid intrinsics, a known
  // noise name with valid parameters, frames_per_shard >= 1, exr only with the native format, a
  // valid sampling section. The model file is read (and checked) by generate().
  void validate() const;
  // The camera preset, intrinsics (with overrides) and the noise model actually used.
  const render::CameraPreset& preset() const;
  render::CameraIntrinsics intrinsics_used() const;
  render::NoiseModel noise_model() const;
  std::string camera_name() const;  // preset name, "+overrides" when intrinsics were overridden
  bool default_model() const { return model.empty() || model == "default"; }
};

// `source` names the file in errors: "icvl.json: output.format: ...".
GeneratorConfig generator_config_from_json(const nlohmann::json& j, const std::string& source);
GeneratorConfig read_generator_config(const std::string& path);
// Every field written (canonical form); from_json(to_json(c)) == c.
nlohmann::json generator_config_to_json(const GeneratorConfig& config);

}  // namespace handforge::generator
