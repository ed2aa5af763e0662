#include "generator/dataset/frame_record_checks.h"

#include <cmath>

#include "core/error.h"
#include "core/number_text.h"

namespace handforge::generator {

namespace {

// Joints closer than this to the camera plane are no hand: a denormal or zeroed label.
constexpr double kMinJointDepthM = 0.001;
// uvd is stored as the projection of xyz_m (docs/formats.md "frames.jsonl"); both are doubles in
// the record, so they agree to rounding.
constexpr double kProjectionTolerancePx = 1e-6;

void check_ground_truth(const DatasetFrame& f, const DatasetInfo& info, const std::string& where) {
  if (!info.imported()) {
    for (auto [missing, name] : {std::pair{!f.joints, "joints"}, std::pair{f.joints && !f.joints->visible, "joints.visible"},
                                 std::pair{!f.pose, "pose"}, std::pair{!f.shape, "shape"},
                                 std::pair{!f.view, "view"}, std::pair{!f.palm, "palm"}})
      if (missing) fail(where, name, "null, expected a value in a generated dataset");
    if (f.source) fail(where, "source", "present, expected none in a generated dataset");
    return;
  }
  const uint64_t without = info.counts.without_joints;
  if (without == 0 && !f.joints) fail(where, "joints", "null, but dataset.json counts every frame with joints");
  if (without == info.counts.frames && f.joints) fail(where, "joints", "present, but dataset.json counts no frame with joints");
}

void check_joints(const FrameJoints& j, const render::CameraIntrinsics& camera, const std::string& where) {
  for (int i = 0; i < render::kJointCount; ++i) {
    const Eigen::Vector3d& p = j.xyz_m[i];
    const std::string name = "joints.xyz_m[" + std::to_string(i) + "]";
    if (!p.allFinite() || p.z() < kMinJointDepthM)
      fail(where, name,
           "[" + number_text(p.x()) + ", " + number_text(p.y()) + ", " + number_text(p.z()) +
               "], expected finite metres in front of the camera (z >= 1 mm)");
    const Eigen::Vector2d uv = camera.project(p);
    const Eigen::Vector3d& uvd = j.uvd[i];
    const bool same = std::abs(uvd.x() - uv.x()) <= kProjectionTolerancePx * std::max(1.0, std::abs(uv.x())) &&
                      std::abs(uvd.y() - uv.y()) <= kProjectionTolerancePx * std::max(1.0, std::abs(uv.y())) &&
                      std::abs(uvd.z() - 1000.0 * p.z()) <= 1e-9 * std::max(1.0, 1000.0 * p.z());
    if (!same)
      fail(where, "joints.uvd[" + std::to_string(i) + "]",
           "[" + number_text(uvd.x()) + ", " + number_text(uvd.y()) + ", " + number_text(uvd.z()) +
               "], expected the projection of joints.xyz_m through the dataset's camera [" + number_text(uv.x()) +
               ", " + number_text(uv.y()) + ", " + number_text(1000.0 * p.z()) + "]");
  }
}

}  // namespace

void check_frame_record(const DatasetFrame& f, const DatasetInfo& info, uint64_t expected, const std::string& where) {
  if (expected >= info.end())
    fail(where, "more frames than dataset.json's " + std::to_string(info.end() - info.first()));
  if (f.index != expected)
    fail(where, "frame index " + std::to_string(f.index) + ", expected " + std::to_string(expected) +
                    " (one record per frame, in frame order)");
  if (f.id != frame_id(f.index)) fail(where, "id '" + f.id + "', expected '" + frame_id(f.index) + "'");
  if (f.files != frame_paths(info, f.index))
    fail(where, "files differ from the layout of dataset.json (expected " + frame_paths(info, f.index).depth + ", ...)");
  if (f.noise != render::noise_kind_name(info.noise.kind))
    fail(where, "noise '" + f.noise + "', dataset.json says '" + std::string(render::noise_kind_name(info.noise.kind)) + "'");
  check_ground_truth(f, info, where);
}

void check_frame_details(const DatasetFrame& f, const DatasetInfo& info, const std::string& where) {
  if (info.imported()) {
    const std::string format = info.source.substr(std::string(kSourceImportedPrefix).size());
    if (!f.source || f.source->format != format)
      fail(where, "source.format",
           (f.source ? "'" + f.source->format + "'" : std::string("missing")) + ", expected '" + format +
               "' (dataset.json source " + info.source + ")");
  }
  if (f.joints) check_joints(*f.joints, info.camera, where);
}

void check_frame_counts(const DatasetCounts& c, const DatasetInfo& info, const std::string& where) {
  if (c.frames != info.end() - info.first())
    fail(where, std::to_string(c.frames) + " frames, expected " + std::to_string(info.end() - info.first()) +
                    " (dataset.json frames [" + std::to_string(info.first()) + ", " + std::to_string(info.end()) + "))");
  if (!(c == info.counts)) fail(where, "counts differ from dataset.json counts");
}

}  // namespace handforge::generator
