#include "generator/dataset/dataset_frame.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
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

// A file named by a frame record: relative to the dataset folder and inside it, so that no reader
// (verify, train, eval, export, merge) opens a file the dataset does not hold.
std::string dataset_file(const json& j, const std::string& source, const std::string& name) {
  const std::string path = string_of(j, source, name);
  const auto refuse = [&](const std::string& why) {
    fail(source, name, "'" + path + "': " + why + ", expected a path inside the dataset folder (e.g. depth/00000000.png)");
  };
  if (path.empty()) refuse("empty");
  if (path.front() == '/') refuse("absolute path");
  if (path.find('\\') != std::string::npos || path.find('\0') != std::string::npos) refuse("backslash or NUL character");
  for (size_t begin = 0; begin <= path.size();) {
    const size_t end = std::min(path.find('/', begin), path.size());
    if (path.compare(begin, end - begin, "..") == 0) refuse("'..' component");
    begin = end + 1;
  }
  return path;
}

std::optional<std::string> optional_file(const json& j, const char* key, const std::string& source) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  return dataset_file(*it, source, std::string("files.") + key);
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

json optional_json(const std::optional<std::string>& s) { return s ? json(*s) : json(nullptr); }

json vectors_json(const std::vector<Eigen::Vector3d>& p) {
  if (p.empty()) return nullptr;
  json a = json::array();
  for (const auto& x : p) a.push_back({x.x(), x.y(), x.z()});
  return a;
}

json source_to_json(const FrameSource& s) {
  return {{"format", s.format},
          {"file", s.file},
          {"joint_set", s.joint_set.empty() ? json(nullptr) : json(s.joint_set)},
          {"uvd", vectors_json(s.uvd)},
          {"xyz", vectors_json(s.xyz)},
          {"box", s.box ? json(*s.box) : json(nullptr)}};
}

std::vector<Eigen::Vector3d> read_vectors(const json& j, const std::string& source, const std::string& name) {
  std::vector<Eigen::Vector3d> out;
  if (j.is_null()) return out;
  if (!j.is_array()) fail(source, name, "expected an array of [a, b, c] triples or null");
  for (const json& p : j) {
    if (!p.is_array() || p.size() != 3) fail(source, name, "expected an array of [a, b, c] triples or null");
    out.emplace_back(number(p[0], source, name), number(p[1], source, name), number(p[2], source, name));
  }
  return out;
}

FrameSource source_from_json(const json& j, const std::string& source) {
  FrameSource s;
  s.format = string_of(field(j, "format", source, "source"), source, "source.format");
  s.file = string_of(field(j, "file", source, "source"), source, "source.file");
  if (const json& set = field(j, "joint_set", source, "source"); !set.is_null())
    s.joint_set = string_of(set, source, "source.joint_set");
  s.uvd = read_vectors(field(j, "uvd", source, "source"), source, "source.uvd");
  s.xyz = read_vectors(field(j, "xyz", source, "source"), source, "source.xyz");
  if (const json& box = field(j, "box", source, "source"); !box.is_null()) {
    if (!box.is_array() || box.size() != 4) fail(source, "source.box", "expected [left, top, right, bottom]");
    std::array<uint32_t, 4> b{};
    for (int i = 0; i < 4; ++i) {
      if (!box[i].is_number_unsigned() || box[i].get<uint64_t>() > 0xffffffffULL)
        fail(source, "source.box", "expected 4 integers in 0..2^32-1, got " + box.dump());
      b[i] = box[i].get<uint32_t>();
    }
    s.box = b;
  }
  return s;
}

}  // namespace

std::string frame_id(uint64_t index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%08llu", static_cast<unsigned long long>(index));
  return buffer;
}

json frame_to_json(const DatasetFrame& f) {
  json files = {{"depth", f.files.depth},
                {"depth_noisy", optional_json(f.files.depth_noisy)},
                {"label", optional_json(f.files.label)},
                {"exr", optional_json(f.files.exr)}};
  if (f.files.amodal) files["amodal"] = *f.files.amodal;  // absent otherwise: earlier records keep their bytes
  json joints = nullptr;
  if (f.joints) {
    json visible = nullptr;
    if (f.joints->visible) {
      visible = json::array();
      for (bool v : *f.joints->visible) visible.push_back(v);
    }
    joints = {{"xyz_m", points_json(f.joints->xyz_m)}, {"uvd", points_json(f.joints->uvd)}, {"visible", visible}};
  }
  json j = {{"id", f.id},
            {"index", f.index},
            {"files", files},
            {"joints", joints},
            {"pose", f.pose ? render::pose_to_json(*f.pose) : json(nullptr)},
            {"shape", f.shape ? render::shape_to_json(*f.shape) : json(nullptr)},
            {"view", f.view ? json{{"class", f.view->view_class}, {"roll", f.view->roll_deg},
                                   {"pitch", f.view->pitch_deg}, {"yaw", f.view->yaw_deg},
                                   {"inplane", f.view->inplane_deg}}
                            : json(nullptr)},
            {"palm", f.palm ? json{{"u", f.palm->u}, {"v", f.palm->v}, {"depth_m", f.palm->depth_m}} : json(nullptr)},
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
  if (f.source) j["source"] = source_to_json(*f.source);
  return j;
}

DatasetFrame frame_from_json(const json& j, const std::string& source) {
  DatasetFrame f;
  f.id = string_of(field(j, "id", source, ""), source, "id");
  const json& index = field(j, "index", source, "");
  if (!index.is_number_unsigned()) fail(source, "index", "expected an integer >= 0, got " + index.dump());
  f.index = index.get<uint64_t>();
  const json& files = field(j, "files", source, "");
  f.files.depth = dataset_file(field(files, "depth", source, "files"), source, "files.depth");
  f.files.label = optional_file(files, "label", source);
  f.files.depth_noisy = optional_file(files, "depth_noisy", source);
  f.files.exr = optional_file(files, "exr", source);
  f.files.amodal = optional_file(files, "amodal", source);
  if (const json& joints = field(j, "joints", source, ""); !joints.is_null()) {
    FrameJoints fj;
    read_points(field(joints, "xyz_m", source, "joints"), source, "joints.xyz_m", fj.xyz_m);
    read_points(field(joints, "uvd", source, "joints"), source, "joints.uvd", fj.uvd);
    if (const json& visible = field(joints, "visible", source, "joints"); !visible.is_null()) {
      if (!visible.is_array() || visible.size() != render::kJointCount)
        fail(source, "joints.visible", "expected 21 booleans or null");
      std::array<bool, render::kJointCount> v{};
      for (int i = 0; i < render::kJointCount; ++i) {
        if (!visible[i].is_boolean()) fail(source, "joints.visible", "expected 21 booleans or null");
        v[i] = visible[i].get<bool>();
      }
      fj.visible = v;
    }
    f.joints = fj;
  }
  if (const json& pose = field(j, "pose", source, ""); !pose.is_null())
    f.pose = render::pose_from_json(pose, source + ": pose");
  if (const json& shape = field(j, "shape", source, ""); !shape.is_null())
    f.shape = render::shape_from_json(shape, source + ": shape");
  if (const json& view = field(j, "view", source, ""); !view.is_null()) {
    FrameView fv;
    const json& cls = field(view, "class", source, "view");
    if (!cls.is_number_integer()) fail(source, "view.class", "expected an integer, got " + cls.dump());
    fv.view_class = cls.get<int>();
    fv.roll_deg = number(field(view, "roll", source, "view"), source, "view.roll");
    fv.pitch_deg = number(field(view, "pitch", source, "view"), source, "view.pitch");
    fv.yaw_deg = number(field(view, "yaw", source, "view"), source, "view.yaw");
    fv.inplane_deg = number(field(view, "inplane", source, "view"), source, "view.inplane");
    f.view = fv;
  }
  if (const json& palm = field(j, "palm", source, ""); !palm.is_null()) {
    FramePalm fp;
    fp.u = number(field(palm, "u", source, "palm"), source, "palm.u");
    fp.v = number(field(palm, "v", source, "palm"), source, "palm.v");
    fp.depth_m = number(field(palm, "depth_m", source, "palm"), source, "palm.depth_m");
    f.palm = fp;
  }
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
  if (auto it = j.find("source"); it != j.end() && !it->is_null()) f.source = source_from_json(*it, source);
  return f;
}

}  // namespace handforge::generator
