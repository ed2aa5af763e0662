#pragma once
// One frame of a native dataset (dataset format v1, docs/formats.md): what one line of
// frames.jsonl holds. Units: xyz in m (camera frame, x right, y down, z forward); uvd = pixel u, v
// (pixel centres at integers) and depth z in mm; angles in degrees; paths relative to the dataset
// folder with '/' separators.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "render/hand/pose.h"
#include "render/hand/shape.h"
#include "render/hand/skeleton.h"

namespace handforge::generator {

// Files of a frame, relative to the dataset folder.
struct FramePaths {
  std::string depth;                  // depth/<id>.png: 16-bit clean depth, mm, 0 = missing
  std::optional<std::string> depth_noisy;  // depth/<id>.noisy.png, absent when the noise is "none"
  std::string label;                  // label/<id>.png: 8-bit part labels 0..18
  std::optional<std::string> exr;     // exr/<id>.exr when the run wrote EXR files
  bool operator==(const FramePaths&) const = default;
};

struct FrameView {
  int view_class = -1;   // 0..134 (thesis label = class + 1), -1 outside the grid
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0, inplane_deg = 0.0;
  bool operator==(const FrameView&) const = default;
};

struct FrameForearm {
  double length_m = 0.0, flexion_deg = 0.0, deviation_deg = 0.0;
  bool operator==(const FrameForearm&) const = default;
};

struct DatasetFrame {
  std::string id;        // zero-padded global frame index (frame_id())
  uint64_t index = 0;    // global frame index in [0, count)
  FramePaths files;
  std::array<Eigen::Vector3d, render::kJointCount> xyz_m{};  // m, camera frame
  std::array<Eigen::Vector3d, render::kJointCount> uvd{};    // px, px, mm (NaN u, v if z <= 0)
  std::array<bool, render::kJointCount> visible{};
  render::HandPose pose;   // camera frame
  render::HandShape shape; // incl. side
  FrameView view;
  double palm_u = 0.0, palm_v = 0.0, palm_depth_m = 0.0;  // px, px, m
  std::optional<FrameForearm> forearm;
  std::optional<double> background_depth_m;  // m
  std::string noise = "none";  // noise kind of depth_noisy: none, structured-light, tof
  uint64_t noise_seed = 0;
  int64_t sequence = -1;           // -1 = not part of a sequence
  int64_t frame_in_sequence = -1;
};

// Zero-padded id of a global frame index: at least 8 digits ("00000042").
std::string frame_id(uint64_t index);

// The frames.jsonl line (without the newline; compact, deterministic key order).
nlohmann::json frame_to_json(const DatasetFrame& frame);
// `source` ("frames.jsonl:12") prefixes every error.
DatasetFrame frame_from_json(const nlohmann::json& j, const std::string& source);

}  // namespace handforge::generator
