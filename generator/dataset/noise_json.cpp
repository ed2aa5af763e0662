#include "generator/dataset/noise_json.h"

#include <set>
#include <type_traits>

#include "core/error.h"

namespace handforge::generator {

using nlohmann::json;
using render::NoiseKind;

namespace {

// One table of (name, member) per parameter struct, shared by the writer and the reader so the two
// cannot drift apart.
template <class F>
void for_each_param(render::StructuredLightParams& p, F&& f) {
  f("baseline_m", p.baseline_m);
  f("disparity_focal_px", p.disparity_focal_px);
  f("disparity_step_px", p.disparity_step_px);
  f("sigma_base_m", p.sigma_base_m);
  f("sigma_quad_m", p.sigma_quad_m);
  f("sigma_z0_m", p.sigma_z0_m);
  f("lateral_jitter_px", p.lateral_jitter_px);
  f("dot_spacing_px", p.dot_spacing_px);
  f("thin_dropout_probability", p.thin_dropout_probability);
  f("edge_jump_m", p.edge_jump_m);
  f("min_range_m", p.min_range_m);
  f("max_range_m", p.max_range_m);
}

template <class F>
void for_each_param(render::TofParams& p, F&& f) {
  f("supersample", p.supersample);
  f("cast_all_subrays", p.cast_all_subrays);
  f("min_return_fraction", p.min_return_fraction);
  f("sigma_base_m", p.sigma_base_m);
  f("sigma_lin_m", p.sigma_lin_m);
  f("sigma_quad_m", p.sigma_quad_m);
  f("grazing_dropout_deg", p.grazing_dropout_deg);
  f("edge_jump_m", p.edge_jump_m);
  f("min_range_m", p.min_range_m);
  f("max_range_m", p.max_range_m);
}

template <class Params>
json params_json(Params p) {
  json j = json::object();
  for_each_param(p, [&](const char* name, auto& v) { j[name] = v; });
  return j;
}

// The parameters of j over `p` (keys j does not have keep p's values).
template <class Params>
Params params_from_json(const json& j, const std::string& source, const std::string& prefix, Params p = {}) {
  if (!j.is_object()) throw Error(source + ": " + prefix + ": expected a JSON object");
  std::set<std::string> known;
  for_each_param(p, [&](const char* name, auto& v) {
    known.insert(name);
    auto it = j.find(name);
    if (it == j.end()) return;
    using Value = std::remove_reference_t<decltype(v)>;
    if constexpr (std::is_same_v<Value, bool>) {
      if (!it->is_boolean()) throw Error(source + ": " + prefix + "." + name + ": expected true or false");
    } else if (!it->is_number()) {
      throw Error(source + ": " + prefix + "." + name + ": expected a number");
    }
    v = it->template get<Value>();
  });
  for (const auto& [key, value] : j.items())
    if (!known.count(key)) throw Error(source + ": " + prefix + "." + key + ": unknown key");
  return p;
}

}  // namespace

json noise_model_to_json(const render::NoiseModel& m) {
  json j = {{"kind", std::string(render::noise_kind_name(m.kind))}};
  if (m.kind == NoiseKind::kStructuredLight) j["structured_light"] = params_json(m.structured_light);
  if (m.kind == NoiseKind::kTimeOfFlight) j["tof"] = params_json(m.tof);
  return j;
}

render::NoiseModel noise_model_from_json(const json& j, const std::string& source) {
  if (!j.is_object() || !j.contains("kind") || !j["kind"].is_string())
    throw Error(source + ": noise: expected {\"kind\": \"none\" | \"structured-light\" | \"tof\", ...}");
  render::NoiseModel m;
  m.kind = render::noise_kind_from_name(j["kind"].get<std::string>());
  for (const auto& [key, value] : j.items()) {
    if (key == "kind") continue;
    if (key == "structured_light")
      m.structured_light = params_from_json<render::StructuredLightParams>(value, source, "noise.structured_light");
    else if (key == "tof")
      m.tof = params_from_json<render::TofParams>(value, source, "noise.tof");
    else
      throw Error(source + ": noise." + key + ": unknown key, expected kind, structured_light or tof");
  }
  return m;
}

render::NoiseModel noise_model_with_overrides(render::NoiseModel m, const json& overrides, const std::string& source) {
  if (!overrides.is_object()) throw Error(source + ": noise: expected a JSON object of parameter sections");
  for (const auto& [key, value] : overrides.items()) {
    if (key == "structured_light")
      m.structured_light = params_from_json(value, source, "noise.structured_light", m.structured_light);
    else if (key == "tof")
      m.tof = params_from_json(value, source, "noise.tof", m.tof);
    else
      throw Error(source + ": noise." + key + ": unknown key, expected structured_light or tof");
  }
  return m;
}

}  // namespace handforge::generator
