#include "render/hand/pose_io.h"
#include "core/atomic_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "core/checked_file.h"
#include "core/error.h"
#include "core/json_numbers.h"

namespace handforge::render {
namespace {

using nlohmann::json;

double number(const json& j, const std::string& field, const std::string& source) {
  if (!j.is_number()) throw Error(source + ": " + field + " = " + j.dump() + ", expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw Error(source + ": " + field + " is not finite");
  return v;
}

std::vector<double> numbers(const json& j, size_t n, const std::string& field,
                            const std::string& source) {
  if (!j.is_array() || j.size() != n)
    throw Error(source + ": " + field + " = " + j.dump() + ", expected an array of " +
                std::to_string(n) + " numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i)
    out.push_back(number(j[i], field + "[" + std::to_string(i) + "]", source));
  return out;
}

void reject_unknown_keys(const json& j, const std::set<std::string>& known,
                         const std::string& source, const std::string& prefix = "") {
  for (const auto& [key, value] : j.items())
    if (!known.count(key)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw Error(source + ": unknown key '" + prefix + key + "', expected one of " + list);
    }
}

}  // namespace

json pose_to_json(const HandPose& pose) {
  json angles = json::object();
  for (int a = 0; a < kAngleCount; ++a) angles[std::string(angle_name(a))] = pose.angles[a];
  return {{"translation_m", {pose.translation.x(), pose.translation.y(), pose.translation.z()}},
          {"rotation_wxyz",
           {pose.rotation.w(), pose.rotation.x(), pose.rotation.y(), pose.rotation.z()}},
          {"angles_rad", angles}};
}

HandPose pose_from_json(const json& j, const std::string& source) {
  if (!j.is_object()) throw Error(source + ": expected a JSON object with a pose");
  reject_unknown_keys(j, {"translation_m", "rotation_wxyz", "angles_rad", "angles_deg"}, source);
  HandPose pose;
  if (j.contains("translation_m")) {
    const auto t = numbers(j["translation_m"], 3, "translation_m", source);
    pose.translation = Eigen::Vector3d(t[0], t[1], t[2]);
  }
  if (j.contains("rotation_wxyz")) {
    const auto q = numbers(j["rotation_wxyz"], 4, "rotation_wxyz", source);
    pose.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    if (std::abs(pose.rotation.norm() - 1.0) > 1e-6)
      throw Error(source + ": rotation_wxyz has norm " + std::to_string(pose.rotation.norm()) +
                  ", expected a unit quaternion");
  }
  const bool rad = j.contains("angles_rad"), deg = j.contains("angles_deg");
  if (rad == deg) throw Error(source + ": expected exactly one of angles_rad or angles_deg");
  const std::string key = rad ? "angles_rad" : "angles_deg";
  const json& angles = j[key];
  if (!angles.is_object()) throw Error(source + ": " + key + " must be an object of named angles");
  std::set<std::string> names;
  for (int a = 0; a < kAngleCount; ++a) names.insert(std::string(angle_name(a)));
  reject_unknown_keys(angles, names, source, key + ".");
  const double unit = rad ? 1.0 : std::numbers::pi / 180.0;
  for (int a = 0; a < kAngleCount; ++a) {
    const std::string name(angle_name(a));
    if (!angles.contains(name)) {
      if (a == kThumbMcpAbd) continue;  // the optional 27th DoF
      throw Error(source + ": " + key + "." + name + " is missing (all 20 angles are required)");
    }
    pose.angles[a] = number(angles[name], key + "." + name, source) * unit;
  }
  return pose;
}

std::string_view side_name(Side side) { return side == Side::kLeft ? "left" : "right"; }

Side side_from_name(std::string_view name, const std::string& source) {
  if (name == "right") return Side::kRight;
  if (name == "left") return Side::kLeft;
  throw Error(source + ": side '" + std::string(name) + "', expected left or right");
}

json shape_to_json(const HandShape& s) {
  json fingers = json::object();
  for (int f = 0; f < kFingerCount; ++f) fingers[std::string(finger_name(f))] = s.finger_length_delta[f];
  return {{"hand_length_m", s.hand_length},
          {"hand_width_m", s.hand_width},
          {"finger_length_delta_m", fingers},
          {"palm_width_delta_m", s.palm_width_delta},
          {"palm_height_delta_m", s.palm_height_delta},
          {"side", side_name(s.side)}};
}

HandShape shape_from_json(const json& j, const std::string& source) {
  if (!j.is_object()) throw Error(source + ": expected a JSON object with a shape");
  reject_unknown_keys(j, {"hand_length_m", "hand_width_m", "finger_length_delta_m",
                          "palm_width_delta_m", "palm_height_delta_m", "side"}, source);
  HandShape s;
  if (j.contains("hand_length_m")) s.hand_length = number(j["hand_length_m"], "hand_length_m", source);
  if (j.contains("hand_width_m")) s.hand_width = number(j["hand_width_m"], "hand_width_m", source);
  if (j.contains("palm_width_delta_m"))
    s.palm_width_delta = number(j["palm_width_delta_m"], "palm_width_delta_m", source);
  if (j.contains("palm_height_delta_m"))
    s.palm_height_delta = number(j["palm_height_delta_m"], "palm_height_delta_m", source);
  if (j.contains("finger_length_delta_m")) {
    const json& f = j["finger_length_delta_m"];
    if (!f.is_object()) throw Error(source + ": finger_length_delta_m must be an object by finger");
    std::set<std::string> names;
    for (int i = 0; i < kFingerCount; ++i) names.insert(std::string(finger_name(i)));
    reject_unknown_keys(f, names, source, "finger_length_delta_m.");
    for (int i = 0; i < kFingerCount; ++i) {
      const std::string name(finger_name(i));
      if (f.contains(name))
        s.finger_length_delta[i] = number(f[name], "finger_length_delta_m." + name, source);
    }
  }
  if (j.contains("side")) {
    if (!j["side"].is_string()) throw Error(source + ": side must be \"left\" or \"right\"");
    s.side = side_from_name(j["side"].get<std::string>(), source);
  }
  try {
    s.validate();
  } catch (const Error& e) {
    throw Error(source + ": " + e.what());
  }
  return s;
}

json read_json_file(const std::string& path) {
  const std::string text = read_checked_file(path, "a JSON document", kMaxDocumentFileBytes);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e400
    throw Error(path + ": invalid JSON (" + std::string(e.what()) + ")");
  }
  require_float_range(j, path);
  return j;
}

HandPose read_pose_json(const std::string& path) { return pose_from_json(read_json_file(path), path); }
HandShape read_shape_json(const std::string& path) { return shape_from_json(read_json_file(path), path); }

void write_json_file(const json& j, const std::string& path, int indent) {
  write_file_atomic(path, j.dump(indent) + "\n");
}

void require_within_limits(const HandPose& pose, const std::string& source,
                           const LimitOptions& options) {
  std::string violation;
  if (!within_limits(pose, options, &violation))
    throw Error(source + ": " + violation + "");
}

}  // namespace handforge::render
