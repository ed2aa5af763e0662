#include "generator/posedb/joints_file.h"

#include <cmath>

#include "core/error.h"
#include "render/hand/pose_io.h"

namespace handforge::generator {
namespace {

Eigen::Vector3d point_from_json(const nlohmann::json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    throw Error(where + " = " + v.dump() + ": expected [x, y, z] in metres");
  const Eigen::Vector3d p(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  if (!p.allFinite()) throw Error(where + ": not finite");
  return p;
}

int joint_from_key(const std::string& key, const std::string& where) {
  int j = render::joint_from_name(key);
  if (j < 0 && !key.empty() && key.find_first_not_of("0123456789") == std::string::npos && key.size() <= 2)
    j = std::stoi(key);
  if (j < 0 || j >= render::kJointCount)
    throw Error(where + ": unknown joint '" + key + "', expected a joint name (wrist, thumb_cmc, ..., little_tip) or 0..20");
  return j;
}

}  // namespace

ObservedJoints observed_joints_from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw Error(source + ": expected a JSON object with \"joints_m\"");
  ObservedJoints out;
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "side" && it.key() != "joints_m")
      throw Error(source + ": unknown key '" + it.key() + "', expected side, joints_m");
  if (j.contains("side")) {
    if (!j["side"].is_string()) throw Error(source + ": side: expected \"right\" or \"left\"");
    out.side = render::side_from_name(j["side"].get<std::string>(), source + ": side");
  }
  if (!j.contains("joints_m")) throw Error(source + ": joints_m missing");
  const nlohmann::json& joints = j["joints_m"];
  for (auto& p : out.xyz) p.setZero();
  if (joints.is_array()) {
    if (joints.size() != render::kJointCount)
      throw Error(source + ": joints_m has " + std::to_string(joints.size()) + " entries, expected 21 (or an object)");
    for (int k = 0; k < render::kJointCount; ++k) {
      if (joints[k].is_null()) continue;
      out.xyz[k] = point_from_json(joints[k], source + ": joints_m[" + std::to_string(k) + "]");
      out.mask |= 1u << k;
    }
  } else if (joints.is_object()) {
    for (auto it = joints.begin(); it != joints.end(); ++it) {
      const std::string where = source + ": joints_m." + it.key();
      const int k = joint_from_key(it.key(), where);
      if (it.value().is_null()) continue;
      out.xyz[k] = point_from_json(it.value(), where);
      out.mask |= 1u << k;
    }
  } else {
    throw Error(source + ": joints_m: expected an object of joint name -> [x, y, z] or an array of 21");
  }
  return out;
}

ObservedJoints read_observed_joints(const std::string& path) {
  return observed_joints_from_json(render::read_json_file(path), path);
}

nlohmann::json observed_joints_to_json(const ObservedJoints& joints) {
  nlohmann::json m = nlohmann::json::object();
  for (int k = 0; k < render::kJointCount; ++k)
    if (joints.mask >> k & 1u)
      m[std::string(render::joint_name(k))] = {joints.xyz[k].x(), joints.xyz[k].y(), joints.xyz[k].z()};
  return {{"side", std::string(render::side_name(joints.side))}, {"joints_m", m}};
}

nlohmann::json pose_matches_to_json(const PoseDatabase& db, const std::vector<PoseMatch>& matches,
                                    render::Side side) {
  nlohmann::json out = nlohmann::json::array();
  for (size_t r = 0; r < matches.size(); ++r) {
    const PoseMatch& m = matches[r];
    const Eigen::Quaterniond q(m.transform.rotation.determinant() < 0
                                   ? Eigen::Matrix3d(render::mirror_x() * m.transform.rotation)
                                   : m.transform.rotation);
    out.push_back({{"rank", r + 1},
                   {"index", m.index},
                   {"rms_mm", m.rms_m * 1000.0},
                   {"scale", m.transform.scale},
                   {"rotation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                   {"mirrored", m.transform.rotation.determinant() < 0},
                   {"translation_m", {m.transform.translation.x(), m.transform.translation.y(),
                                      m.transform.translation.z()}},
                   {"articulation", render::pose_to_json(db.articulation(m.index))},
                   {"shape", render::shape_to_json(db.shape(m.index))},
                   {"placed_pose", render::pose_to_json(db.placed_pose(m, side))},
                   {"placed_shape", render::shape_to_json(db.scaled_shape(m, side))}});
  }
  return out;
}

}  // namespace handforge::generator
