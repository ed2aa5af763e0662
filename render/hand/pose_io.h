#pragma once
// JSON form of poses and shapes.
//
// Pose:  {"translation_m": [x, y, z], "rotation_wxyz": [w, x, y, z],
//         "angles_rad": {"thumb_cmc_flex": 0.1, ...}}   (or "angles_deg" with degrees)
//   All 20 core angles are required; "thumb_mcp_abd" is optional; translation and rotation
//   default to 0 and identity. Written with "angles_rad", so a round trip is exact.
// Shape: {"hand_length_m": 0.19075, "hand_width_m": 0.0847,
//         "finger_length_delta_m": {"thumb": 0, "index": 0, ...}, "palm_width_delta_m": 0,
//         "palm_height_delta_m": 0, "side": "right"}   every key optional (reference defaults).
// Unknown keys are errors (they are typos more often than not).
#include <nlohmann/json.hpp>
#include <string>

#include "render/hand/joint_limits.h"
#include "render/hand/pose.h"
#include "render/hand/shape.h"

namespace handforge::render {

nlohmann::json pose_to_json(const HandPose& pose);
// `source` names the file (or field) in error messages.
HandPose pose_from_json(const nlohmann::json& j, const std::string& source);
nlohmann::json shape_to_json(const HandShape& shape);
HandShape shape_from_json(const nlohmann::json& j, const std::string& source);

HandPose read_pose_json(const std::string& path);
HandShape read_shape_json(const std::string& path);
// Atomic write (tmp + rename) of a JSON document, pretty-printed with `indent` (-1 = compact).
void write_json_file(const nlohmann::json& j, const std::string& path, int indent = 2);
nlohmann::json read_json_file(const std::string& path);

// Throws Error "<source>: <violation>" when the pose is outside the joint limits.
void require_within_limits(const HandPose& pose, const std::string& source,
                           const LimitOptions& options = {});

std::string_view side_name(Side side);
Side side_from_name(std::string_view name, const std::string& source);

}  // namespace handforge::render
