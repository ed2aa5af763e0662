#include "generator/dataset/dataset_frame.h"

#include <cmath>
#include <cstdio>

#include "render/error.h"
#include "render/hand/pose_io.h"

namespace handforge::generator {

using nlohmann::json;

namespace {

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json points_json(const std::array<Eigen::Vector3d, render::kJointCount>& p) {
  json a = json::array();
  for (const auto& x : p) a.push_back({number_or_null(x.x()), number_or_null(x.y()), number_or_null(x.z())});
  return a;
}

[[noreturn]] void fail(const std::string& source, const std::string& field, const std::string& what) {
  throw Error(source + ": " + field + ": " + what);
}

const json& field(const json& j, const char* key, const std::string& source, const std::string& where) {
  if (!j.is_object()) fail(source, where, "expected a JSON object, got " + j.dump());
  auto it = j.find(key);
  if (it == j.end()) fail(source, where.empty() ? key : where + "." + key, "missing");
  return *it;
}

double number(const json& j, const std::string& source, const std::string& name, bool allow_null = false) {
  if (allow_null && j.is_null()) return NAN;
  if (!j.is_number()) fail(source, name, "expected a number, got " + j.dump());
  return j.get<double>();
}

std::string string_of(const json& j, const std::string& source, const std::string& name) {
  if (!j.is_string()) fail(source, name, "expected a string, got " + j.dump());
  return j.get<std::string>();
}

std::optional<std::string> optional_string(const json& j, const char* key, const std::string& source) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  return string_of(*it, source, std::string("files.") + key);
}

void read_points(const json& j, const std::string& source, const std::string& name,
                 std::array<Eigen::Vector3d, render::kJointCount>& out) {
  if (!j.is_array() || j.size() != render::kJointCount)
    fail(source, name, "expected 21 [x, y, z] triples");
  for (int i = 0; i < render::kJointCount; ++i) {
    const json& p = j[i];
    if (!p.is_array() || p.size() != 3) fail(source, name, "expected 21 [x, y, z] triples");
    for (int k = 0; k < 3; ++k) out[i][k] = number(p[k], source, name, true);
  }
}

}  // namespace

std::string frame_id(uint64_t index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%08llu", static_cast<unsigned long long>(index));
  return buffer;
}

json frame_to_json(const DatasetFrame& f) {
  json files = {{"depth", f.files.depth},
                {"depth_noisy", f.files.depth_noisy ? json(*f.files.depth_noisy) : json(nullptr)},
                {"label", f.files.label},
                {"exr", f.files.exr ? json(*f.files.exr) : json(nullptr)}};
  json visible = json::array();
  for (bool v : f.visible) visible.push_back(v);
  json j = {{"id", f.id},
            {"index", f.index},
            {"files", files},
            {"joints", {{"xyz_m", points_json(f.xyz_m)}, {"uvd", points_json(f.uvd)}, {"visible", visible}}},
            {"pose", render::pose_to_json(f.pose)},
            {"shape", render::shape_to_json(f.shape)},
            {"view", {{"class", f.view.view_class}, {"roll", f.view.roll_deg}, {"pitch", f.view.pitch_deg},
                      {"yaw", f.view.yaw_deg}, {"inplane", f.view.inplane_deg}}},
            {"palm", {{"u", f.palm_u}, {"v", f.palm_v}, {"depth_m", f.palm_depth_m}}},
            {"forearm", f.forearm ? json{{"length_m", f.forearm->length_m},
                                         {"flexion_deg", f.forearm->flexion_deg},
                                         {"deviation_deg", f.forearm->deviation_deg}}
                                  : json(nullptr)},
            {"background_depth_m", f.background_depth_m ? json(*f.background_depth_m) : json(nullptr)},
            {"noise", f.noise},
            {"noise_seed", f.noise_seed}};
  if (f.sequence >= 0) {
    j["sequence"] = f.sequence;
    j["frame_in_sequence"] = f.frame_in_sequence;
  }
  return j;
}

DatasetFrame frame_from_json(const json& j, const std::string& source) {
  DatasetFrame f;
  f.id = string_of(field(j, "id", source, ""), source, "id");
  const json& index = field(j, "index", source, "");
  if (!index.is_number_unsigned()) fail(source, "index", "expected an integer >= 0, got " + index.dump());
  f.index = index.get<uint64_t>();
  const json& files = field(j, "files", source, "");
  f.files.depth = string_of(field(files, "depth", source, "files"), source, "files.depth");
  f.files.label = string_of(field(files, "label", source, "files"), source, "files.label");
  f.files.depth_noisy = optional_string(files, "depth_noisy", source);
  f.files.exr = optional_string(files, "exr", source);
  const json& joints = field(j, "joints", source, "");
  read_points(field(joints, "xyz_m", source, "joints"), source, "joints.xyz_m", f.xyz_m);
  read_points(field(joints, "uvd", source, "joints"), source, "joints.uvd", f.uvd);
  const json& visible = field(joints, "visible", source, "joints");
  if (!visible.is_array() || visible.size() != render::kJointCount)
    fail(source, "joints.visible", "expected 21 booleans");
  for (int i = 0; i < render::kJointCount; ++i) {
    if (!visible[i].is_boolean()) fail(source, "joints.visible", "expected 21 booleans");
    f.visible[i] = visible[i].get<bool>();
  }
  f.pose = render::pose_from_json(field(j, "pose", source, ""), source + ": pose");
  f.shape = render::shape_from_json(field(j, "shape", source, ""), source + ": shape");
  const json& view = field(j, "view", source, "");
  const json& cls = field(view, "class", source, "view");
  if (!cls.is_number_integer()) fail(source, "view.class", "expected an integer, got " + cls.dump());
  f.view.view_class = cls.get<int>();
  f.view.roll_deg = number(field(view, "roll", source, "view"), source, "view.roll");
  f.view.pitch_deg = number(field(view, "pitch", source, "view"), source, "view.pitch");
  f.view.yaw_deg = number(field(view, "yaw", source, "view"), source, "view.yaw");
  f.view.inplane_deg = number(field(view, "inplane", source, "view"), source, "view.inplane");
  const json& palm = field(j, "palm", source, "");
  f.palm_u = number(field(palm, "u", source, "palm"), source, "palm.u");
  f.palm_v = number(field(palm, "v", source, "palm"), source, "palm.v");
  f.palm_depth_m = number(field(palm, "depth_m", source, "palm"), source, "palm.depth_m");
  if (auto it = j.find("forearm"); it != j.end() && !it->is_null()) {
    FrameForearm fa;
    fa.length_m = number(field(*it, "length_m", source, "forearm"), source, "forearm.length_m");
    fa.flexion_deg = number(field(*it, "flexion_deg", source, "forearm"), source, "forearm.flexion_deg");
    fa.deviation_deg =
        number(field(*it, "deviation_deg", source, "forearm"), source, "forearm.deviation_deg");
    f.forearm = fa;
  }
  if (auto it = j.find("background_depth_m"); it != j.end() && !it->is_null())
    f.background_depth_m = number(*it, source, "background_depth_m");
  f.noise = string_of(field(j, "noise", source, ""), source, "noise");
  const json& seed = field(j, "noise_seed", source, "");
  if (!seed.is_number_unsigned()) fail(source, "noise_seed", "expected an integer >= 0, got " + seed.dump());
  f.noise_seed = seed.get<uint64_t>();
  if (auto it = j.find("sequence"); it != j.end()) {
    if (!it->is_number_integer()) fail(source, "sequence", "expected an integer, got " + it->dump());
    f.sequence = it->get<int64_t>();
    const json& k = field(j, "frame_in_sequence", source, "");
    if (!k.is_number_integer()) fail(source, "frame_in_sequence", "expected an integer, got " + k.dump());
    f.frame_in_sequence = k.get<int64_t>();
  }
  return f;
}

}  // namespace handforge::generator
