#include "generator/formats/public_format.h"

#include <sstream>

#include "core/error.h"
#include "render/sensor/camera_presets.h"

namespace handforge::generator {

std::string_view format_name(PublicFormat format) {
  switch (format) {
    case PublicFormat::kIcvl: return "icvl";
    case PublicFormat::kNyu: return "nyu";
    case PublicFormat::kMsra: return "msra";
    case PublicFormat::kHands2017: return "hands2017";
  }
  return "?";
}

PublicFormat format_from_name(std::string_view name, const std::string& what) {
  if (name == "icvl") return PublicFormat::kIcvl;
  if (name == "nyu") return PublicFormat::kNyu;
  if (name == "msra") return PublicFormat::kMsra;
  if (name == "hands2017") return PublicFormat::kHands2017;
  throw Error(what + " '" + std::string(name) + "': unknown, expected icvl, nyu, msra or hands2017");
}

std::string_view format_camera_preset(PublicFormat format) { return format_name(format); }

std::string_view format_joint_set(PublicFormat format) {
  switch (format) {
    case PublicFormat::kIcvl: return "icvl16";
    case PublicFormat::kNyu: return "nyu36";
    case PublicFormat::kMsra: return "msra21";
    case PublicFormat::kHands2017: return "hands21";
  }
  return "?";
}

namespace {
std::string describe(const render::CameraIntrinsics& k) {
  std::ostringstream s;
  s << k.width << "x" << k.height << " fx " << k.fx << " fy " << k.fy << " cx " << k.cx << " cy " << k.cy;
  return s.str();
}
}  // namespace

void require_format_camera(PublicFormat format, const render::CameraIntrinsics& camera, const std::string& dataset) {
  const render::CameraIntrinsics& want = render::camera_preset(format_camera_preset(format)).intrinsics;
  if (camera == want) return;
  throw Error(dataset + ": camera " + describe(camera) + ", but the " + std::string(format_name(format)) +
              " layout is " + describe(want) + " (generate with --camera " +
              std::string(format_camera_preset(format)) + "; handforge does not resample)");
}

}  // namespace handforge::generator
