#pragma once
// Observed joints for `handforge posedb query` (and for IK from labelled joints): a JSON object
//   {"side": "right",                                  optional, "right" | "left"
//    "joints_m": {"wrist": [0.01, 0.02, 0.45], "index_tip": [...], ...}}
// joint names as render/hand/skeleton.h (or indices "0".."20" as keys); positions in metres, camera
// frame; joints not listed are not observed. "joints_m" may instead be an array of 21 entries, each
// [x, y, z] or null. Errors name the file and the field.
#include <nlohmann/json.hpp>
#include <string>

#include "generator/posedb/pose_database.h"

namespace handforge::generator {

struct ObservedJoints {
  JointArray xyz{};           // m; entries outside `mask` are zero
  JointMask mask = 0;
  render::Side side = render::Side::kRight;
};

ObservedJoints observed_joints_from_json(const nlohmann::json& j, const std::string& source);
ObservedJoints read_observed_joints(const std::string& path);
nlohmann::json observed_joints_to_json(const ObservedJoints& joints);

// The query answer as JSON: per match its rank, index, rms (mm), scale, rotation (w x y z; for a
// left hand of the mirrored alignment), translation (m), the stored articulation (pose JSON) and
// shape, and the placed pose (pose_database.h placed_pose).
nlohmann::json pose_matches_to_json(const PoseDatabase& db, const std::vector<PoseMatch>& matches,
                                    render::Side side);

}  // namespace handforge::generator
