#include "generator/formats/dataset_import.h"

#include <chrono>
#include <filesystem>

#include "core/error.h"
#include "core/progress.h"
#include "generator/dataset/dataset_writer.h"
#include "generator/formats/layout.h"
#include "generator/formats/layout_io.h"
#include "render/sensor/camera_presets.h"

namespace handforge::generator {

namespace fs = std::filesystem;

void ImportOptions::validate() const {
  if (source.empty()) throw Error("SRC: empty, expected the folder of a public layout");
  if (out.empty()) throw Error("--out: empty, expected an output folder");
  format_from_name(format, "--format");
  if (nyu_camera < 1 || nyu_camera > 3) throw Error("--nyu-camera " + std::to_string(nyu_camera) + ": expected 1, 2 or 3");
  if (side != "right" && side != "left") throw Error("--side '" + side + "': expected right or left");
}

namespace {

DatasetFrame frame_record(const DatasetWriter& writer, uint64_t index, const ImportedFrame& in,
                          const render::CameraIntrinsics& camera) {
  DatasetFrame f;
  f.id = frame_id(index);
  f.index = index;
  f.files = writer.paths(index);
  if (in.xyz_m) {
    FrameJoints j;
    j.xyz_m = *in.xyz_m;
    for (int k = 0; k < render::kJointCount; ++k) {
      const Eigen::Vector3d& p = j.xyz_m[k];
      const Eigen::Vector2d uv = p.z() > 0 ? camera.project(p) : Eigen::Vector2d(NAN, NAN);
      j.uvd[k] = {uv.x(), uv.y(), p.z() * 1000.0};
    }
    f.joints = j;  // visibility unknown
  }
  f.noise = "none";
  f.sequence = in.sequence;
  f.frame_in_sequence = in.frame_in_sequence;
  f.source = in.source;
  return f;
}

}  // namespace

ImportSummary import_dataset(const ImportOptions& o) {
  o.validate();
  const auto start = std::chrono::steady_clock::now();
  const PublicFormat format = format_from_name(o.format, "--format");
  const std::string camera_name = o.camera.empty() ? std::string(format_camera_preset(format)) : o.camera;
  const render::CameraPreset& preset = render::camera_preset(camera_name);
  LayoutReaderOptions ro;
  ro.nyu_camera = o.nyu_camera;
  ro.side = o.side == "left" ? render::Side::kLeft : render::Side::kRight;
  auto reader = make_layout_reader(format, o.source, preset.intrinsics, ro);

  DatasetInfo info;
  info.source = kSourceImportedPrefix + std::string(format_name(format));
  info.camera_name = camera_name;
  info.camera = preset.intrinsics;
  info.noise = render::NoiseModel{};  // kind none: the captured depth is the only depth
  info.labels = false;
  info.count = reader->count();
  nlohmann::json options = {{"format", format_name(format)}, {"source", o.source}, {"camera", camera_name},
                            {"count", info.count}, {"found", reader->description()}};
  if (format == PublicFormat::kNyu) options["nyu_camera"] = o.nyu_camera;
  info.generator = {{"import", options}};

  std::error_code ec;
  const bool out_existed = fs::exists(o.out, ec);
  DatasetWriter writer(o.out, info);
  ImportSummary s;
  s.out = o.out;
  s.format = std::string(format_name(format));
  s.camera = camera_name;
  s.fingerprint = info.fingerprint();
  s.frames = info.count;
  s.joints = reader->has_joints();
  if (writer.state() == DatasetWriter::State::kComplete) {
    s.already_complete = s.complete = true;
    return s;
  }
  const bool fresh = writer.state() == DatasetWriter::State::kFresh;
  try {
    uint64_t done = 0;
    for (uint64_t i = 0; i < info.count; ++i) done += writer.frame_complete(i);
    Progress progress("import " + s.format, info.count, done, o.progress);
    ImportedFrame in;
    for (uint64_t i = 0; i < info.count; ++i) {
      if (o.cancel && o.cancel->load()) {
        s.stopped_early = true;
        break;
      }
      const bool complete = writer.frame_complete(i);
      if (!reader->next(in, !complete)) throw Error(o.source + ": ended after " + std::to_string(i) + " of " +
                                                    std::to_string(info.count) + " frames (changed while importing?)");
      if (complete) {
        ++s.kept;
        continue;
      }
      FrameImages images;
      images.depth = millimetres_to_metres(in.depth_mm);
      writer.write_frame(frame_record(writer, i, in, info.camera), images);
      s.rounded_pixels += in.rounded_pixels;
      ++s.imported;
      progress.add();
    }
    progress.finish();
    if (!s.stopped_early) {
      writer.finish();
      s.complete = true;
    }
  } catch (const Error&) {
    // Bad input: this import can never finish, so a fresh one leaves nothing behind.
    if (fresh) {
      fs::remove_all(o.out, ec);
      if (out_existed) fs::create_directories(o.out, ec);
    }
    throw;
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace handforge::generator
