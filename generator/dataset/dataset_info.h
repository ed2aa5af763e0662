#pragma once
// dataset.json of dataset format v1 (docs/formats.md): what a dataset is (camera, noise model,
// joint set, generator config with seed and count), how its files are laid out, and its counts.
// dataset.json is written last and atomically: a folder with dataset.json is a finished dataset.
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "generator/dataset/dataset_frame.h"
#include "generator/sampling/viewpoint.h"
#include "render/camera/camera.h"
#include "render/noise/noise_model.h"

namespace handforge::generator {

inline constexpr const char* kDatasetFormatName = "handforge-dataset";
inline constexpr int kDatasetFormatVersion = 1;

enum class DatasetLayout {
  kNative,      // frames.jsonl + depth/, label/, optional exr/
  kWebDataset,  // shard-%06d.tar with KEY.depth.png, KEY.noisy.png, KEY.label.png, KEY.json
};
std::string_view layout_name(DatasetLayout layout);          // "native", "webdataset"
DatasetLayout layout_from_name(std::string_view name, const std::string& source);

// Frame counts of a dataset (or shard), accumulated from its frames.
struct DatasetCounts {
  uint64_t frames = 0;
  uint64_t right = 0, left = 0;
  uint64_t with_forearm = 0, with_background = 0;
  uint64_t outside_grid = 0;                                  // view class -1
  std::array<uint64_t, kViewClassCount> view_classes{};       // frames per view class 0..134
  // Frames lacking ground truth (imported datasets; always 0 for generated ones). A frame without
  // a shape counts as neither right nor left; a frame without a view counts as outside_grid.
  uint64_t without_joints = 0, without_labels = 0, without_shape = 0;
  bool operator==(const DatasetCounts&) const = default;
  void add(const DatasetFrame& frame);
};

// The contiguous part [first, end) of the frame range [0, count) one shard wrote.
struct ShardRange {
  int index = 0;    // 0-based shard index K of K/N
  int count = 1;    // N
  uint64_t first = 0, end = 0;
  bool operator==(const ShardRange&) const = default;
};

inline constexpr const char* kSourceSynthetic = "synthetic";
inline constexpr const char* kSourceImportedPrefix = "imported:";

struct DatasetInfo {
  // "synthetic" (handforge generate) or "imported:<format>" (handforge dataset import: icvl, nyu,
  // msra). dataset.json has a "source" key only for imported datasets.
  std::string source = kSourceSynthetic;
  bool imported() const { return source != kSourceSynthetic; }
  std::string camera_name;              // preset name ("icvl"), "+overrides" when intrinsics changed
  render::CameraIntrinsics camera;
  render::NoiseModel noise;             // noise model of the noisy depth (kind none: no noisy files)
  nlohmann::json generator;             // the complete generator config (count, seed, sampling, ...);
                                        // for imported datasets {"import": the importer's options}
  uint64_t count = 0;                   // frames of the whole run, [0, count)
  DatasetLayout layout = DatasetLayout::kNative;
  bool exr = false;                     // exr/<id>.exr written (native layout)
  bool labels = true;                   // label/<id>.png written (false for imported datasets)
  bool amodal = false;                  // amodal part masks written (amodal/<id>.png, <id>.amodal.png)
  int frames_per_shard = 1000;          // frames per tar (webdataset layout)
  std::optional<ShardRange> shard;      // set in the output of one shard of a sharded run
  DatasetCounts counts;                 // of the frames this folder holds

  // Frames this folder holds: [first, end).
  uint64_t first() const { return shard ? shard->first : 0; }
  uint64_t end() const { return shard ? shard->end : count; }
  // 16 hex digits of FNV-1a 64 over the compact dump of `generator`: the identity of a run.
  std::string fingerprint() const;
};

// The dataset.json document (pretty-printed by the writer; deterministic).
nlohmann::json dataset_info_to_json(const DatasetInfo& info);
// Reads what dataset_info_to_json wrote; checks format name and version. `source` names the file.
DatasetInfo dataset_info_from_json(const nlohmann::json& j, const std::string& source);
DatasetInfo read_dataset_info(const std::string& path);

std::string fnv1a64_hex(const std::string& bytes);

// File names of frame `index` in a dataset of this layout: relative paths for native
// (depth/<id>.png, depth/<id>.noisy.png when noisy, label/<id>.png when labels, exr/<id>.exr when exr,
// amodal/<id>.png when amodal), tar member names for webdataset (<id>.depth.png, <id>.noisy.png,
// <id>.label.png, <id>.amodal.png).
FramePaths frame_paths(const DatasetInfo& info, uint64_t index);

}  // namespace handforge::generator
