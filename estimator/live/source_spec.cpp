#include "estimator/live/source_spec.h"

#include <charconv>
#include <filesystem>

#include "core/error.h"
#include "estimator/live/directory_source.h"
#include "estimator/live/openni2_source.h"
#include "estimator/live/pipe_source.h"

namespace handforge::estimator {
namespace {

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

render::CameraIntrinsics required_camera(const SourceOptions& o, const std::string& spec, const std::string& why) {
  if (!o.camera) throw Error("--source " + spec + ": " + why + " needs --camera PRESET (see 'handforge cameras')");
  return *o.camera;
}

}  // namespace

std::unique_ptr<FrameSource> open_frame_source(const std::string& spec, const SourceOptions& o) {
  if (starts_with(spec, "dir:")) {
    std::string path = spec.substr(4);
    double fps = 30.0;
    // A trailing ":<number>" is the frame rate, unless the whole thing is an existing folder.
    const auto colon = path.rfind(':');
    std::error_code ec;
    if (colon != std::string::npos && !std::filesystem::is_directory(path, ec)) {
      const std::string rate = path.substr(colon + 1);
      const auto r = std::from_chars(rate.data(), rate.data() + rate.size(), fps);
      if (r.ec != std::errc() || r.ptr != rate.data() + rate.size() || !(fps > 0.0))
        throw Error("--source " + spec + ": frame rate '" + rate + "', expected a number > 0 (dir:PATH[:FPS])");
      path = path.substr(0, colon);
    }
    if (path.empty()) throw Error("--source " + spec + ": empty folder, expected dir:PATH[:FPS]");
    const bool dataset = std::filesystem::exists(path + "/dataset.json", ec);
    const render::CameraIntrinsics camera =
        dataset ? render::CameraIntrinsics{} : required_camera(o, spec, "a folder of PNG frames");
    return std::make_unique<DirectorySource>(path, fps, camera, o.depth);
  }
  if (starts_with(spec, "pipe:")) {
    const std::string path = spec.substr(5);
    if (path.empty()) throw Error("--source " + spec + ": empty path, expected pipe:PATH");
    return std::make_unique<PipeSource>(path, required_camera(o, spec, "raw frames"));
  }
  if (starts_with(spec, "oni:")) {
    const std::string file = spec.substr(4);
    if (file.empty()) throw Error("--source " + spec + ": empty path, expected oni:FILE");
    return open_openni2_source(file, spec, o.camera);
  }
  if (spec == "openni2") return open_openni2_source("", spec, o.camera);
  if (starts_with(spec, "openni2:")) return open_openni2_source(spec.substr(8), spec, o.camera);
  throw Error("--source '" + spec + "': unknown, expected dir:PATH[:FPS], pipe:PATH, oni:FILE or openni2");
}

}  // namespace handforge::estimator
