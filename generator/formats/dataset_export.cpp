#include "generator/formats/dataset_export.h"

#include <chrono>
#include <filesystem>

#include "core/error.h"
#include "core/progress.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/formats/layout.h"
#include "generator/formats/layout_io.h"
#include "render/image/image_io.h"

namespace handforge::generator {

namespace fs = std::filesystem;

void ExportOptions::validate() const {
  if (dataset.empty()) throw Error("DIR: empty, expected a dataset folder");
  if (out.empty()) throw Error("--out: empty, expected an output folder");
  format_from_name(format, "--format");
  if (!depth.empty() && depth != "clean" && depth != "noisy")
    throw Error("--depth '" + depth + "': expected clean or noisy");
  std::error_code ec;
  if (fs::exists(out, ec) && fs::exists(dataset, ec) && fs::equivalent(out, dataset, ec))
    throw Error("--out " + out + ": is the dataset itself, expected another folder");
}

namespace {

// Removes the staging folder unless the export got to the end.
struct Staging {
  std::string path;
  bool keep = false;
  ~Staging() {
    if (keep) return;
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

ExportSummary export_dataset(const ExportOptions& o) {
  o.validate();
  const auto start = std::chrono::steady_clock::now();
  const PublicFormat format = format_from_name(o.format, "--format");
  DatasetReader reader(o.dataset);
  const DatasetInfo& info = reader.info();
  const std::string dataset_json = reader.dir() + "/dataset.json";
  require_format_camera(format, info.camera, dataset_json);

  const bool has_noisy = info.noise.kind != render::NoiseKind::kNone;
  const std::string depth = o.depth.empty() ? (has_noisy ? "noisy" : "clean") : o.depth;
  if (depth == "noisy" && !has_noisy)
    throw Error(dataset_json + ": noise none: the dataset has no noisy depth (use --depth clean)");
  const uint64_t frames = info.counts.frames;
  const uint64_t unlabelled = info.counts.without_joints;
  if (unlabelled != 0 && unlabelled != frames)
    throw Error(dataset_json + ": " + std::to_string(unlabelled) + " of " + std::to_string(frames) +
                " frames have no joints: the " + std::string(format_name(format)) +
                " label files need joints for every frame or for none");
  const bool with_joints = unlabelled == 0 && frames > 0;

  std::error_code ec;
  if (fs::exists(o.out, ec) && !(fs::is_directory(o.out, ec) && fs::is_empty(o.out, ec)))
    throw Error(o.out + ": exists and is not an empty folder: refusing to overwrite it, choose another --out");
  Staging staging{o.out + ".partial"};
  fs::remove_all(staging.path, ec);
  fs::create_directories(staging.path, ec);
  if (ec) throw Error(staging.path + ": cannot create the folder (" + ec.message() + ")");

  auto writer = make_layout_writer(format, staging.path, info.camera, with_joints);
  Progress progress("export " + std::string(format_name(format)), frames, 0, o.progress);
  const std::string own_format(format_name(format));
  DatasetFrame f;
  uint64_t position = 0;
  while (reader.next(f)) {
    ExportFrame e;
    e.position = position++;
    const std::string& file = depth == "noisy" ? *f.files.depth_noisy : f.files.depth;
    e.depth_mm = read_depth_png_mm(reader.path(file), info.camera);
    // Only MSRA uses the labels (to segment the hand).
    if (format == PublicFormat::kMsra && f.files.label) e.labels = render::read_label_png(reader.path(*f.files.label), render::image_size(info.camera));
    if (f.joints) e.xyz_m = f.joints->xyz_m;
    if (f.source && f.source->format == own_format) e.source = &*f.source;
    writer->add(e);
    progress.add();
  }
  ExportSummary s;
  s.label_files = writer->finish();
  progress.finish();

  // Everything is written: OUT appears at once (rename replaces an empty folder).
  fs::rename(staging.path, o.out, ec);
  if (ec) throw Error(o.out + ": cannot rename " + staging.path + " onto it (" + ec.message() + ")");
  staging.keep = true;
  s.out = o.out;
  s.format = own_format;
  s.depth = depth;
  s.frames = position;
  s.joints = with_joints;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace handforge::generator
