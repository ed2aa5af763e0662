#include "render/image/frame_files.h"

#include <filesystem>
#include <system_error>

#include "core/error.h"
#include "render/hand/pose_io.h"
#include "render/image/image_io.h"
#include "render/image/preview.h"

namespace handforge::render {

namespace {

nlohmann::json camera_json(const std::string& name, const CameraIntrinsics& k) {
  return {{"name", name}, {"width", k.width}, {"height", k.height}, {"fx", k.fx},
          {"fy", k.fy},   {"cx", k.cx},       {"cy", k.cy}};
}

nlohmann::json header_json(const FrameRecord& f) {
  return {{"camera", camera_json(f.camera_name, f.camera)},
          {"pose", pose_to_json(f.pose)},
          {"shape", f.shape ? shape_to_json(*f.shape) : nlohmann::json(nullptr)},
          {"model", f.model_source},
          {"noise", f.noise},
          {"depth_units", "m in memory and EXR, mm in the 16-bit PNG; 0 = missing"},
          {"labels", "0 background, 1 palm, 2-16 finger segments, 17 forearm, 18 scene objects"}};
}

}  // namespace

nlohmann::json frame_json(const FrameRecord& f) {
  if (!f.result || !f.depth) throw Error("frame record: no render result, expected a rendered frame");
  nlohmann::json j = header_json(f);
  nlohmann::json joints = nlohmann::json::array();
  for (int i = 0; i < kJointCount; ++i) {
    const Eigen::Vector3d& p = f.result->joints[i];
    const Eigen::Vector3d& uvd = f.result->uvd[i];
    joints.push_back({{"index", i},
                      {"name", joint_name(i)},
                      {"xyz_m", {p.x(), p.y(), p.z()}},
                      {"uvd", {uvd.x(), uvd.y(), uvd.z()}},
                      {"visible", f.result->visible[i]}});
  }
  j["joints"] = joints;
  j["visibility_rule"] =
      "visible when the rendered depth at the joint's pixel is missing or >= z - (joint radius + "
      "tolerance)";
  return j;
}

std::array<std::string, 5> write_frame_files(const std::string& prefix, const FrameRecord& f) {
  if (prefix.empty()) throw Error("--out: empty prefix, expected a path prefix such as out/frame");
  const nlohmann::json doc = frame_json(f);
  const std::filesystem::path parent = std::filesystem::path(prefix).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) throw Error(parent.string() + ": cannot create the output directory (" + ec.message() + ")");
  }
  const std::array<std::string, 5> paths = {prefix + ".depth.png", prefix + ".label.png",
                                            prefix + ".exr", prefix + ".json",
                                            prefix + ".preview.png"};
  const RenderOutput& image = f.result->image;
  write_depth_png(paths[0], *f.depth);
  write_label_png(paths[1], image.labels);
  ExrFrame exr{*f.depth, image.labels, image.mask, f.camera, header_json(f).dump()};
  write_exr(paths[2], exr);
  write_json_file(doc, paths[3]);
  std::array<Eigen::Vector2d, kJointCount> uv;
  for (int i = 0; i < kJointCount; ++i) uv[i] = f.result->uvd[i].head<2>();
  write_preview_png(paths[4], *f.depth, image.labels, uv, f.result->visible);
  return paths;
}

}  // namespace handforge::render
