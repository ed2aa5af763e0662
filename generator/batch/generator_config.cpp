#include "generator/batch/generator_config.h"

#include <set>

#include "core/error.h"
#include "generator/dataset/noise_json.h"
#include "render/hand/pose_io.h"

namespace handforge::generator {

using nlohmann::json;

namespace {


void check_keys(const json& j, const std::string& source, const std::string& prefix,
                std::initializer_list<const char*> keys) {
  if (!j.is_object()) fail(source, prefix.empty() ? "config" : prefix, "expected a JSON object, got " + j.dump());
  const std::set<std::string> known(keys.begin(), keys.end());
  for (const auto& [key, value] : j.items()) {
    if (known.count(key)) continue;
    std::string list;
    for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
    fail(source, prefix.empty() ? key : prefix + "." + key, "unknown key, expected one of " + list);
  }
}

template <class T>
void get_number(const json& j, const char* key, const std::string& source, const std::string& prefix,
                std::optional<T>& out) {
  if (!j.contains(key)) return;
  const json& v = j[key];
  const std::string name = prefix + "." + key;
  if constexpr (std::is_integral_v<T>) {
    if (!v.is_number_integer()) fail(source, name, "expected an integer, got " + v.dump());
  } else {
    if (!v.is_number()) fail(source, name, "expected a number, got " + v.dump());
  }
  out = v.get<T>();
}

}  // namespace

void GeneratorConfig::validate() const {
  if (count < 0) throw Error("count: " + std::to_string(count) + ", expected >= 0 frames");
  const render::CameraPreset& p = preset();
  (void)render::apply_overrides(p.intrinsics, intrinsics);
  const render::NoiseModel noise_used = noise_model();  // an unknown name: "noise: 'x', expected ..."
  try {
    noise_used.validate();
  } catch (const Error& e) {
    throw Error(std::string("noise.") + e.what());
  }
  if (frames_per_shard < 1)
    throw Error("output.frames_per_shard: " + std::to_string(frames_per_shard) + ", expected >= 1");
  if (exr && format != DatasetLayout::kNative)
    throw Error("output.exr: true with format webdataset, expected EXR files only in the native format");
  sampling.validate();
}

const render::CameraPreset& GeneratorConfig::preset() const { return render::camera_preset(camera); }

render::CameraIntrinsics GeneratorConfig::intrinsics_used() const {
  return render::apply_overrides(preset().intrinsics, intrinsics);
}

render::NoiseModel GeneratorConfig::noise_model() const {
  render::NoiseModel m = preset().noise;
  if (noise != "preset") m.kind = render::noise_kind_from_name(noise);
  return noise_model_with_overrides(m, noise_params, "config");
}

std::string GeneratorConfig::camera_name() const {
  return intrinsics.any() ? camera + "+overrides" : camera;
}

GeneratorConfig generator_config_from_json(const json& j, const std::string& source) {
  GeneratorConfig c;
  check_keys(j, source, "", {"count", "seed", "camera", "noise", "model", "output", "sampling"});
  if (j.contains("count")) {
    if (!j["count"].is_number_integer()) fail(source, "count", "expected an integer, got " + j["count"].dump());
    c.count = j["count"].get<int64_t>();
    if (c.count < 0) fail(source, "count", std::to_string(c.count) + ", expected >= 0 frames");
  }
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) fail(source, "seed", "expected an integer >= 0, got " + j["seed"].dump());
    c.seed = j["seed"].get<uint64_t>();
  }
  if (j.contains("camera")) {
    const json& cam = j["camera"];
    if (cam.is_string()) {
      c.camera = cam.get<std::string>();
    } else {
      check_keys(cam, source, "camera", {"preset", "width", "height", "fx", "fy", "cx", "cy"});
      if (cam.contains("preset")) {
        if (!cam["preset"].is_string()) fail(source, "camera.preset", "expected a string");
        c.camera = cam["preset"].get<std::string>();
      }
      get_number(cam, "width", source, "camera", c.intrinsics.width);
      get_number(cam, "height", source, "camera", c.intrinsics.height);
      get_number(cam, "fx", source, "camera", c.intrinsics.fx);
      get_number(cam, "fy", source, "camera", c.intrinsics.fy);
      get_number(cam, "cx", source, "camera", c.intrinsics.cx);
      get_number(cam, "cy", source, "camera", c.intrinsics.cy);
    }
  }
  if (j.contains("model")) {
    if (!j["model"].is_string()) fail(source, "model", "expected a string, got " + j["model"].dump());
    c.model = j["model"].get<std::string>();
  }
  if (j.contains("noise")) {
    const json& n = j["noise"];
    if (n.is_object()) {
      check_keys(n, source, "noise", {"kind", "tof", "structured_light"});
      if (n.contains("kind")) {
        if (!n["kind"].is_string()) fail(source, "noise.kind", "expected preset, none, structured-light or tof");
        c.noise = n["kind"].get<std::string>();
      }
      c.noise_params = n;
      c.noise_params.erase("kind");
      (void)noise_model_with_overrides(render::NoiseModel{}, c.noise_params, source);  // names, types
    } else if (n.is_string()) {
      c.noise = n.get<std::string>();
    } else {
      fail(source, "noise", "expected a name or {\"kind\": name, \"tof\": {...}, ...}, got " + n.dump());
    }
  }
  if (j.contains("output")) {
    const json& o = j["output"];
    check_keys(o, source, "output", {"format", "exr", "amodal", "frames_per_shard"});
    if (o.contains("format")) {
      if (!o["format"].is_string()) fail(source, "output.format", "expected native or webdataset");
      c.format = layout_from_name(o["format"].get<std::string>(), source + ": output.format");
    }
    if (o.contains("exr")) {
      if (!o["exr"].is_boolean()) fail(source, "output.exr", "expected true or false");
      c.exr = o["exr"].get<bool>();
    }
    if (o.contains("amodal")) {
      if (!o["amodal"].is_boolean()) fail(source, "output.amodal", "expected true or false");
      c.amodal = o["amodal"].get<bool>();
    }
    std::optional<int> per;
    get_number(o, "frames_per_shard", source, "output", per);
    if (per) c.frames_per_shard = *per;
  }
  if (j.contains("sampling")) c.sampling = sampling_config_from_json(j["sampling"], source + ": sampling");
  try {
    c.validate();
  } catch (const Error& e) {
    const std::string what = e.what();
    throw Error(what.rfind(source, 0) == 0 ? what : source + ": " + what);
  }
  return c;
}

GeneratorConfig read_generator_config(const std::string& path) {
  return generator_config_from_json(render::read_json_file(path), path);
}

json generator_config_to_json(const GeneratorConfig& c) {
  json camera = {{"preset", c.camera}};
  const auto& k = c.intrinsics;
  if (k.width) camera["width"] = *k.width;
  if (k.height) camera["height"] = *k.height;
  if (k.fx) camera["fx"] = *k.fx;
  if (k.fy) camera["fy"] = *k.fy;
  if (k.cx) camera["cx"] = *k.cx;
  if (k.cy) camera["cy"] = *k.cy;
  json noise = c.noise;
  if (!c.noise_params.empty()) {
    noise = c.noise_params;
    noise["kind"] = c.noise;
  }
  json output = {{"format", std::string(layout_name(c.format))}, {"exr", c.exr},
                 {"frames_per_shard", c.frames_per_shard}};
  if (c.amodal) output["amodal"] = true;  // absent when off: earlier runs keep their fingerprint
  return {{"count", c.count},
          {"seed", c.seed},
          {"camera", camera},
          {"noise", noise},
          {"model", c.model},
          {"output", output},
          {"sampling", sampling_config_to_json(c.sampling)}};
}

}  // namespace handforge::generator
