#pragma once
// JSON form of a sensor noise model (render/noise/noise_model.h) for dataset.json: the kind and
// every parameter of that kind, in the units of the parameter structs (m, px, deg).
//   {"kind": "structured-light", "structured_light": {"baseline_m": 0.075, ...}}
//   {"kind": "tof", "tof": {"supersample": 3, ...}}
//   {"kind": "none"}
#include <nlohmann/json.hpp>
#include <string>

#include "render/noise/noise_model.h"

namespace handforge::generator {

nlohmann::json noise_model_to_json(const render::NoiseModel& model);
// Inverse of noise_model_to_json (unknown keys are errors); `source` prefixes every error.
render::NoiseModel noise_model_from_json(const nlohmann::json& j, const std::string& source);
// `base` with some of its parameters replaced: overrides = {"tof": {"supersample": 2, ...},
// "structured_light": {...}} (either section optional, any subset of its keys). Unknown sections or
// keys and non-numbers are errors naming "noise.<section>.<key>"; the values are not validated here
// (NoiseModel::validate).
render::NoiseModel noise_model_with_overrides(render::NoiseModel base, const nlohmann::json& overrides,
                                              const std::string& source);

}  // namespace handforge::generator
