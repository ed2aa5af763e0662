#pragma once
// The batch engine (docs/design.md §6): renders frames [first, end) of a run
// in parallel into a dataset folder (dataset/dataset_writer.h).
//   - Frame i is a function of (config, i) only (FrameSampler, per-frame noise seeds, one renderer
//     per worker thread): the same options give the same bytes at any thread count.
//   - Shard K/N (K 0-based, 0 <= K < N) writes the contiguous frames
//     [floor(count K / N), floor(count (K + 1) / N)); `handforge dataset merge` joins the N shard
//     folders into the dataset a single run writes.
//   - Resume: running the same options on a folder an interrupted run left behind keeps its
//     complete frames and renders the rest; the finished folder is byte-identical. A folder holding
//     another dataset is refused.
//   - Memory does not grow with the frame count: frames are rendered, written and dropped; the
//     frame index is the only state, records are streamed from disk at the end.
//   - The hand (config "model"): the parametric default hand, or a rig (docs/hand_model.md, "Mesh
//     and rigs"). The sampler always works on the parametric skeleton of the frame's shape (the
//     reference shape with a rig, which needs sampling.shape.vary false): pose collision tests,
//     placement (the palm centre, the reference hand inside the image) and the background plane's
//     depth. A rig is posed with the same pose on its own skeleton: the loader puts its wrist and
//     palm frame where the reference hand's are, so its proportions and its zero pose (its bind
//     pose) are what differ; the frame's joints and labels are the rig's, its palm record the
//     sampled one.
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "core/shard.h"
#include "core/stage_profile.h"
#include "generator/batch/generator_config.h"
#include "generator/dataset/dataset_info.h"

namespace handforge::generator {

struct GenerateOptions {
  // The config: read from config_path when set, else `config` (defaults when neither).
  std::string config_path;
  std::optional<GeneratorConfig> config;
  // Overrides of config fields (flags of `handforge generate`).
  std::optional<int64_t> count;
  std::optional<std::string> camera;  // preset name
  render::IntrinsicsOverrides intrinsics;
  std::optional<std::string> noise;   // preset, none, structured-light, tof
  std::optional<uint64_t> seed;
  std::optional<std::string> format;  // native, webdataset
  std::optional<bool> exr;
  std::optional<bool> amodal;
  std::optional<int> frames_per_shard;
  // How to run (never changes the bytes).
  int threads = 0;                    // worker threads; 0 = all cores
  ShardSpec shard;
  std::string out;                    // output folder
  bool progress = true;               // progress bar / lines on stderr
  bool profile = false;               // time each frame's stages (GenerateSummary::profile)
  const std::atomic<bool>* cancel = nullptr;  // set by a signal handler: stop after current frames

  // Throws Error naming the option: out set, threads >= 0, 0 <= shard.index < shard.count, count >= 0.
  void validate() const;
  // The config with the overrides applied, validated.
  GeneratorConfig resolve() const;
};

struct GenerateSummary {
  std::string out;
  uint64_t count = 0;             // frames of the run
  uint64_t first = 0, end = 0;    // this shard's frames
  uint64_t rendered = 0;          // frames rendered by this invocation
  uint64_t kept = 0;              // complete frames found from an interrupted run
  bool already_complete = false;  // the finished dataset was already there
  bool complete = false;          // dataset.json written
  std::string stopped;            // why it stopped early ("interrupted"), empty when complete
  double seconds = 0.0;           // wall time of this invocation
  double setup_seconds = 0.0;     // of which before the first frame: config, hand model, resume scan
  double frames_per_second = 0.0; // rendered / rendering wall time
  int threads = 0;
  std::string fingerprint;
  DatasetCounts counts;
  // With GenerateOptions::profile: every worker thread's time in the rendered frames, by stage,
  // summed over the threads (frames = rendered).
  std::optional<StageTimes> profile;
};

GenerateSummary generate(const GenerateOptions& options);

// The DatasetInfo (without counts) a run of `config` writes for `shard`.
DatasetInfo dataset_info_for(const GeneratorConfig& config, const ShardSpec& shard);

}  // namespace handforge::generator
