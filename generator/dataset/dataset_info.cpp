#include "generator/dataset/dataset_info.h"

#include <algorithm>
#include <cstdio>

#include "core/error.h"
#include "generator/dataset/noise_json.h"
#include "handforge/version.h"
#include "render/hand/pose_io.h"
#include "render/hand/shape.h"
#include "render/hand/skeleton.h"
#include "render/raycast/ray_caster.h"

namespace handforge::generator {

using nlohmann::json;

std::string_view layout_name(DatasetLayout layout) {
  return layout == DatasetLayout::kNative ? "native" : "webdataset";
}

DatasetLayout layout_from_name(std::string_view name, const std::string& source) {
  if (name == "native") return DatasetLayout::kNative;
  if (name == "webdataset") return DatasetLayout::kWebDataset;
  throw Error(source + ": format '" + std::string(name) + "', expected native or webdataset");
}

void DatasetCounts::add(const DatasetFrame& f) {
  ++frames;
  if (f.shape) (f.shape->side == render::Side::kLeft ? left : right) += 1;
  else ++without_shape;
  without_joints += !f.joints.has_value();
  without_labels += !f.files.label.has_value();
  with_forearm += f.forearm.has_value();
  with_background += f.background_depth_m.has_value();
  if (f.view && f.view->view_class >= 0 && f.view->view_class < kViewClassCount) ++view_classes[f.view->view_class];
  else ++outside_grid;
}

std::string fnv1a64_hex(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

FramePaths frame_paths(const DatasetInfo& info, uint64_t index) {
  const std::string id = frame_id(index);
  const bool noisy = info.noise.kind != render::NoiseKind::kNone;
  FramePaths p;
  if (info.layout == DatasetLayout::kNative) {
    p.depth = "depth/" + id + ".png";
    if (noisy) p.depth_noisy = "depth/" + id + ".noisy.png";
    if (info.labels) p.label = "label/" + id + ".png";
    if (info.exr) p.exr = "exr/" + id + ".exr";
    if (info.amodal) p.amodal = "amodal/" + id + ".png";
  } else {
    p.depth = id + ".depth.png";
    if (noisy) p.depth_noisy = id + ".noisy.png";
    if (info.labels) p.label = id + ".label.png";
    if (info.amodal) p.amodal = id + ".amodal.png";
  }
  return p;
}

std::string DatasetInfo::fingerprint() const { return fnv1a64_hex(generator.dump()); }

namespace {

json joint_set_json() {
  json names = json::array(), parents = json::array();
  for (int j = 0; j < render::kJointCount; ++j) {
    names.push_back(std::string(render::joint_name(j)));
    parents.push_back(render::joint_parent(j));
  }
  return {{"name", "canonical21"}, {"count", render::kJointCount}, {"names", names}, {"parents", parents}};
}

json labels_json() {
  json parts = json::array();
  parts.push_back({{"label", 0}, {"code", "BG"}, {"name", "background"}});
  for (int p = 1; p <= render::kPartCount; ++p) {
    std::string name = p == render::kPartPalm ? "palm"
                       : p == render::kPartForearm
                           ? "forearm"
                           : std::string(render::joint_name(render::bone_joint(render::part_bone(p))));
    parts.push_back({{"label", p}, {"code", std::string(render::part_code(p))}, {"name", name}});
  }
  parts.push_back({{"label", render::kLabelSceneObject}, {"code", "S"}, {"name", "scene object"}});
  return parts;
}

// The without_* counts only in imported datasets: generated datasets keep their bytes.
json counts_json(const DatasetCounts& c, bool imported) {
  json j = {{"frames", c.frames},         {"right", c.right},
            {"left", c.left},             {"with_forearm", c.with_forearm},
            {"with_background", c.with_background}, {"outside_grid", c.outside_grid},
            {"view_classes", c.view_classes}};
  if (imported) {
    j["without_joints"] = c.without_joints;
    j["without_labels"] = c.without_labels;
    j["without_shape"] = c.without_shape;
  }
  return j;
}

constexpr const char* kAmodalNative = "amodal/<id>.png";
constexpr const char* kAmodalMember = "<id>.amodal.png";

// The amodal masks are named only when written: datasets without them keep their bytes.
json layout_json(const DatasetInfo& info) {
  if (info.layout == DatasetLayout::kNative) {
    json native = {{"kind", "native"},
            {"frames", "frames.jsonl"},
            {"id", "frame index, zero-padded to at least 8 digits"},
            {"depth", "depth/<id>.png"},
            {"depth_noisy", info.noise.kind == render::NoiseKind::kNone ? json(nullptr)
                                                                        : json("depth/<id>.noisy.png")},
            {"label", info.labels ? json("label/<id>.png") : json(nullptr)},
            {"exr", info.exr ? json("exr/<id>.exr") : json(nullptr)}};
    if (info.amodal) native["amodal"] = kAmodalNative;
    return native;
  }
  json members = {"<id>.depth.png", "<id>.noisy.png", "<id>.label.png", "<id>.json"};
  if (info.amodal) members.insert(members.end() - 1, kAmodalMember);
  return {{"kind", "webdataset"},
          {"shards", "shard-%06d.tar"},
          {"frames_per_shard", info.frames_per_shard},
          {"shard_of_frame", "index / frames_per_shard"},
          {"members", members}};
}

bool names_amodal(const json& layout, DatasetLayout kind) {
  if (kind == DatasetLayout::kNative) return layout.contains("amodal") && !layout["amodal"].is_null();
  const auto it = layout.find("members");
  return it != layout.end() && it->is_array() && std::find(it->begin(), it->end(), kAmodalMember) != it->end();
}

[[noreturn]] void bad(const std::string& source, const std::string& field, const std::string& what) {
  throw Error(source + ": " + field + ": " + what);
}

const json& need(const json& j, const char* key, const std::string& source, const std::string& where = "") {
  if (!j.is_object() || !j.contains(key)) bad(source, where.empty() ? key : where + "." + key, "missing");
  return j.at(key);
}

uint64_t need_u64(const json& j, const char* key, const std::string& source, const std::string& where = "") {
  const json& v = need(j, key, source, where);
  if (!v.is_number_unsigned()) bad(source, where.empty() ? key : where + "." + key, "expected an integer >= 0, got " + v.dump());
  return v.get<uint64_t>();
}

}  // namespace

json dataset_info_to_json(const DatasetInfo& info) {
  const json shape_ranges = {
      {"hand_length_m", {render::kHandLengthRange.min, render::kHandLengthRange.max}},
      {"hand_width_m", {render::kHandWidthRange.min, render::kHandWidthRange.max}},
      {"finger_length_delta_m", {render::kFingerLengthDeltaRange.min, render::kFingerLengthDeltaRange.max}},
      {"palm_delta_m", {render::kPalmDeltaRange.min, render::kPalmDeltaRange.max}}};
  json sampled_shape = nullptr;
  if (info.generator.contains("sampling") && info.generator["sampling"].contains("shape"))
    sampled_shape = info.generator["sampling"]["shape"];
  const render::CameraIntrinsics& k = info.camera;
  json j = {
      {"format", kDatasetFormatName},
      {"version", kDatasetFormatVersion},
      {"fingerprint", info.fingerprint()},
      {"handforge_version", kVersion},
      {"camera", {{"preset", info.camera_name}, {"width", k.width}, {"height", k.height},
                  {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy},
                  {"model", "pinhole, x right, y down, z forward; pixel centres at integer (u, v)"}}},
      {"noise", noise_model_to_json(info.noise)},
      {"units", {{"xyz", "m, camera frame"}, {"uvd", "u, v pixels; d = z in mm"},
                 {"depth_png", "uint16 mm, 0 = missing"}, {"angles", "deg"}}},
      {"joint_set", joint_set_json()},
      {"labels", labels_json()},
      {"shape_ranges", {{"foundation", shape_ranges}, {"sampled", sampled_shape}}},
      {"generator", info.generator},
      {"count", info.count},
      {"frames", {{"first", info.first()}, {"end", info.end()}}},
      {"shard", info.shard ? json{{"index", info.shard->index}, {"count", info.shard->count},
                                  {"first", info.shard->first}, {"end", info.shard->end}}
                           : json(nullptr)},
      {"layout", layout_json(info)},
      {"counts", counts_json(info.counts, info.imported())}};
  if (info.imported()) j["source"] = info.source;
  return j;
}

DatasetInfo dataset_info_from_json(const json& j, const std::string& source) {
  if (!j.is_object()) bad(source, "document", "expected a JSON object");
  const json& format = need(j, "format", source);
  if (format != kDatasetFormatName)
    bad(source, "format", format.dump() + ", expected \"" + kDatasetFormatName + "\"");
  const json& version = need(j, "version", source);
  if (version != kDatasetFormatVersion)
    bad(source, "version", version.dump() + ", expected " + std::to_string(kDatasetFormatVersion));
  DatasetInfo info;
  if (auto it = j.find("source"); it != j.end()) {
    const std::string prefix = kSourceImportedPrefix;
    if (!it->is_string() || it->get<std::string>().rfind(prefix, 0) != 0 || it->get<std::string>().size() == prefix.size())
      bad(source, "source", it->dump() + ", expected \"imported:<format>\" (generated datasets have no source key)");
    info.source = it->get<std::string>();
  }
  const json& cam = need(j, "camera", source);
  if (!need(cam, "preset", source, "camera").is_string()) bad(source, "camera.preset", "expected a string");
  info.camera_name = cam["preset"].get<std::string>();
  try {
    info.camera.width = need(cam, "width", source, "camera").get<int>();
    info.camera.height = need(cam, "height", source, "camera").get<int>();
    info.camera.fx = need(cam, "fx", source, "camera").get<double>();
    info.camera.fy = need(cam, "fy", source, "camera").get<double>();
    info.camera.cx = need(cam, "cx", source, "camera").get<double>();
    info.camera.cy = need(cam, "cy", source, "camera").get<double>();
  } catch (const nlohmann::json::exception& e) {
    bad(source, "camera", std::string("expected numbers (") + e.what() + ")");
  }
  info.camera.validate();
  info.noise = noise_model_from_json(need(j, "noise", source), source);
  info.generator = need(j, "generator", source);
  info.count = need_u64(j, "count", source);
  const json& layout = need(j, "layout", source);
  info.layout = layout_from_name(need(layout, "kind", source, "layout").get<std::string>(), source);
  if (info.layout == DatasetLayout::kNative) {
    info.exr = !need(layout, "exr", source, "layout").is_null();
    info.labels = !need(layout, "label", source, "layout").is_null();
  } else {
    info.frames_per_shard = static_cast<int>(need_u64(layout, "frames_per_shard", source, "layout"));
    if (info.frames_per_shard < 1) bad(source, "layout.frames_per_shard", "expected >= 1");
  }
  info.amodal = names_amodal(layout, info.layout);
  const json& shard = need(j, "shard", source);
  if (!shard.is_null()) {
    ShardRange s;
    s.index = static_cast<int>(need_u64(shard, "index", source, "shard"));
    s.count = static_cast<int>(need_u64(shard, "count", source, "shard"));
    s.first = need_u64(shard, "first", source, "shard");
    s.end = need_u64(shard, "end", source, "shard");
    if (s.count < 1 || s.index >= s.count || s.first > s.end || s.end > info.count)
      bad(source, "shard", shard.dump() + ": inconsistent with count " + std::to_string(info.count));
    info.shard = s;
  }
  const json& counts = need(j, "counts", source);
  DatasetCounts& c = info.counts;
  c.frames = need_u64(counts, "frames", source, "counts");
  c.right = need_u64(counts, "right", source, "counts");
  c.left = need_u64(counts, "left", source, "counts");
  c.with_forearm = need_u64(counts, "with_forearm", source, "counts");
  c.with_background = need_u64(counts, "with_background", source, "counts");
  c.outside_grid = need_u64(counts, "outside_grid", source, "counts");
  const json& vc = need(counts, "view_classes", source, "counts");
  if (!vc.is_array() || vc.size() != kViewClassCount)
    bad(source, "counts.view_classes", "expected 135 counts");
  for (int i = 0; i < kViewClassCount; ++i) {
    if (!vc[i].is_number_unsigned()) bad(source, "counts.view_classes", "expected 135 integers >= 0");
    c.view_classes[i] = vc[i].get<uint64_t>();
  }
  for (auto [key, value] : {std::pair{"without_joints", &c.without_joints}, std::pair{"without_labels", &c.without_labels},
                            std::pair{"without_shape", &c.without_shape}})
    if (counts.contains(key)) *value = need_u64(counts, key, source, "counts");
  const json& fp = need(j, "fingerprint", source);
  if (fp != info.fingerprint())
    bad(source, "fingerprint", fp.dump() + " does not match the generator config (" + info.fingerprint() +
                                   "): the file was edited");
  return info;
}

DatasetInfo read_dataset_info(const std::string& path) {
  return dataset_info_from_json(render::read_json_file(path), path);
}

}  // namespace handforge::generator
