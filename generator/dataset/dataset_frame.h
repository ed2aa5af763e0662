#pragma once
// One frame of a native dataset (dataset format v1, docs/formats.md): what one line of
// frames.jsonl holds. Units: xyz in m (camera frame, x right, y down, z forward); uvd = pixel u, v
// (pixel centres at integers) and depth z in mm; angles in degrees; paths relative to the dataset
// folder with '/' separators.
// Generated (synthetic) frames have every field. Imported real captures (generator/formats/) have
// depth only, plus joints when the source had a label file: labels, joints, visibility, pose, shape,
// view and palm are optional (null in frames.jsonl), and `source` records where the frame came from.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "render/hand/joint_positions.h"
#include "render/hand/pose.h"
#include "render/hand/shape.h"
#include "render/hand/skeleton.h"

namespace handforge::generator {

// Files of a frame, relative to the dataset folder.
struct FramePaths {
  std::string depth;                  // depth/<id>.png: 16-bit clean depth, mm, 0 = missing
  std::optional<std::string> depth_noisy;  // depth/<id>.noisy.png, absent when the noise is "none"
  std::optional<std::string> label;   // label/<id>.png: 8-bit part labels 0..18; absent when imported
  std::optional<std::string> exr;     // exr/<id>.exr when the run wrote EXR files
  std::optional<std::string> amodal;  // amodal/<id>.png: 16-bit amodal part mask, when the run wrote them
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

// The 21 canonical joints of a frame.
struct FrameJoints {
  std::array<Eigen::Vector3d, render::kJointCount> xyz_m = render::zero_joints();  // m, camera frame
  std::array<Eigen::Vector3d, render::kJointCount> uvd = render::zero_joints();    // px, px, mm (NaN u, v if z <= 0)
  // Nothing in front of the joint's own surface; absent when unknown (imported frames).
  std::optional<std::array<bool, render::kJointCount>> visible;
};

// Where the placement put the palm centre.
struct FramePalm {
  double u = 0.0, v = 0.0, depth_m = 0.0;  // px, px, m
  bool operator==(const FramePalm&) const = default;
};

// The origin of an imported frame, kept so that exporting it again reproduces the source files
// (generator/formats/, docs/formats.md). Joints are kept exactly as the source file had them, in
// the source's joint order, units and axes.
struct FrameSource {
  std::string format;     // the importer: "icvl", "nyu", "msra"
  std::string file;       // the source depth file, relative to the source folder
  std::string joint_set;  // order of uvd / xyz (render/hand/joint_sets.h); empty: the source had no joints
  std::vector<Eigen::Vector3d> uvd;  // u, v px, d mm, as in the label file (icvl, nyu); may be empty
  std::vector<Eigen::Vector3d> xyz;  // mm in the source's axes (nyu: y up; msra: y up, z negated); may be empty
  std::optional<std::array<uint32_t, 4>> box;  // msra .bin: left, top, right, bottom (px; right, bottom exclusive)
};

struct DatasetFrame {
  std::string id;        // zero-padded global frame index (frame_id())
  uint64_t index = 0;    // global frame index in [0, count)
  FramePaths files;
  std::optional<FrameJoints> joints;      // absent: no joint labels (an unlabelled real capture)
  std::optional<render::HandPose> pose;   // camera frame; absent when imported
  std::optional<render::HandShape> shape; // incl. side; absent when imported
  std::optional<FrameView> view;          // absent when imported
  std::optional<FramePalm> palm;          // absent when imported
  std::optional<FrameForearm> forearm;
  std::optional<double> background_depth_m;  // m
  std::string noise = "none";  // noise kind of depth_noisy: none, structured-light, tof
  uint64_t noise_seed = 0;
  int64_t sequence = -1;           // -1 = not part of a sequence
  int64_t frame_in_sequence = -1;
  std::optional<FrameSource> source;  // imported frames only (no "source" key otherwise)
};

// Zero-padded id of a global frame index: at least 8 digits ("00000042").
std::string frame_id(uint64_t index);

// The frames.jsonl line (without the newline; compact, deterministic key order).
nlohmann::json frame_to_json(const DatasetFrame& frame);
// `source` ("frames.jsonl:12") prefixes every error.
DatasetFrame frame_from_json(const nlohmann::json& j, const std::string& source);

}  // namespace handforge::generator
