#include "generator/batch/generate.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "core/progress.h"
#include "generator/batch/frame_renderer.h"
#include "generator/dataset/dataset_writer.h"
#include "render/hand/default_model.h"

namespace handforge::generator {

namespace {

// The hands a run poses (generator_config.h, "model"): the model as a right hand, and its mirror
// for left hands, as `render --model` loads them.
struct Hands {
  render::HandModel right, left;
};

Hands load_hands(const std::string& path_or_empty) {
  Hands hands{render::load_model_or_default(path_or_empty, render::Side::kRight), {}};
  hands.left = render::mirrored(hands.right);
  return hands;
}

// The parametric default hand (assets/models/default_hand.glb, rebound to the parametric skeleton
// by load_model_or_default) is loaded once per process; a rig once per run, before anything is
// written, so an unreadable file or a rig with varied shapes leaves the output folder untouched.
// `source` names the config in errors.
std::shared_ptr<const Hands> hands_for(const GeneratorConfig& config, const std::string& source) {
  if (config.default_model()) {
    static const auto hands = std::make_shared<const Hands>(load_hands(""));
    return hands;
  }
  std::shared_ptr<const Hands> hands;
  try {
    hands = std::make_shared<const Hands>(load_hands(config.model));
  } catch (const Error& e) {
    fail(source, "model", e.what());
  }
  // Shapes pose the parametric skeleton through bone scales; a rig keeps its own (docs/hand_model.md).
  if (!hands->right.shape && config.sampling.shape.vary)
    fail(source, "sampling.shape.vary: true with model '" + config.model + "', a rig with its own "
                 "proportions; expected false (shapes apply to the parametric default hand only)");
  return hands;
}

// A fresh run that fails before it completes a frame leaves `out` as it found it (absent, or
// empty), not a partial dataset that a corrected config would be refused for ("holds a different
// dataset"); once a frame is complete the run is an interrupted one, kept for resuming.
void discard_fresh_output(const std::string& out, bool existed) {
  std::error_code ec;
  if (!existed) {
    std::filesystem::remove_all(out, ec);
    return;
  }
  for (const auto& entry : std::filesystem::directory_iterator(out, ec)) std::filesystem::remove_all(entry.path(), ec);
}

}  // namespace

void GenerateOptions::validate() const {
  if (out.empty()) throw Error("--out: missing, expected an output folder");
  if (threads < 0) throw Error("--threads: " + std::to_string(threads) + ", expected >= 0 (0 = all cores)");
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count)
    throw Error("--shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) +
                ": expected K/N with 0 <= K < N (K is 0-based)");
  if (count && *count < 0) throw Error("--count: " + std::to_string(*count) + ", expected >= 0 frames");
  if (frames_per_shard && *frames_per_shard < 1)
    throw Error("--frames-per-shard: " + std::to_string(*frames_per_shard) + ", expected >= 1");
}

GeneratorConfig GenerateOptions::resolve() const {
  GeneratorConfig c = !config_path.empty() ? read_generator_config(config_path)
                      : config             ? *config
                                           : GeneratorConfig{};
  if (count) c.count = *count;
  if (camera) c.camera = *camera;
  if (intrinsics.width) c.intrinsics.width = intrinsics.width;
  if (intrinsics.height) c.intrinsics.height = intrinsics.height;
  if (intrinsics.fx) c.intrinsics.fx = intrinsics.fx;
  if (intrinsics.fy) c.intrinsics.fy = intrinsics.fy;
  if (intrinsics.cx) c.intrinsics.cx = intrinsics.cx;
  if (intrinsics.cy) c.intrinsics.cy = intrinsics.cy;
  if (noise) c.noise = *noise;
  if (seed) c.seed = *seed;
  if (format) c.format = layout_from_name(*format, "--format");
  if (exr) c.exr = *exr;
  if (amodal) c.amodal = *amodal;
  if (frames_per_shard) c.frames_per_shard = *frames_per_shard;
  c.validate();
  return c;
}

DatasetInfo dataset_info_for(const GeneratorConfig& c, const ShardSpec& shard) {
  DatasetInfo info;
  info.camera_name = c.camera_name();
  info.camera = c.intrinsics_used();
  info.noise = c.noise_model();
  info.generator = generator_config_to_json(c);
  info.count = static_cast<uint64_t>(c.count);
  info.layout = c.format;
  info.exr = c.exr;
  info.amodal = c.amodal;
  info.frames_per_shard = c.frames_per_shard;
  if (shard.count > 1) {
    const uint64_t n = info.count;
    info.shard = ShardRange{shard.index, shard.count, shard.first(n), shard.end(n)};
    // Tars hold frames [t F, (t + 1) F): a shard must not split one, so merged shards are the tars
    // of one run.
    if (c.format == DatasetLayout::kWebDataset) {
      const uint64_t per = static_cast<uint64_t>(c.frames_per_shard);
      for (uint64_t b : {info.shard->first, info.shard->end})
        if (b % per != 0 && b != n)
          throw Error("--shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) +
                      ": frame " + std::to_string(b) + " splits a tar of " + std::to_string(per) +
                      " frames; with --format webdataset choose count / N as a multiple of "
                      "frames_per_shard");
    }
  }
  return info;
}

GenerateSummary generate(const GenerateOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  options.validate();
  const GeneratorConfig config = options.resolve();
  const DatasetInfo info = dataset_info_for(config, options.shard);
  const std::shared_ptr<const Hands> hands =
      hands_for(config, options.config_path.empty() ? "config" : options.config_path);
  GenerateSummary s;
  s.out = options.out;
  s.count = info.count;
  s.first = info.first();
  s.end = info.end();
  s.fingerprint = info.fingerprint();
  s.threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();

  const bool out_existed = std::filesystem::exists(options.out);
  DatasetWriter writer(options.out, info);
  const bool fresh = writer.state() == DatasetWriter::State::kFresh;
  if (writer.state() == DatasetWriter::State::kComplete) {
    s.already_complete = s.complete = true;
    s.counts = writer.finish();
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return s;
  }

  const render::CameraIntrinsics camera = config.intrinsics_used();
  const render::NoiseModel noise = config.noise_model();
  const FrameSampler sampler(config.sampling, camera);

  // Complete frames of an interrupted run are kept: count them first for the progress bar.
  const bool resume = writer.state() == DatasetWriter::State::kResume;
  uint64_t kept = 0;
  if (resume)
    for (uint64_t i = s.first; i < s.end; ++i) kept += writer.frame_complete(i);
  s.kept = kept;

  Progress progress("generate", s.end - s.first, kept, options.progress);
  std::atomic<uint64_t> rendered{0};
  std::atomic<bool> stopped{false};
  const auto t_render = std::chrono::steady_clock::now();
  s.setup_seconds = std::chrono::duration<double>(t_render - t0).count();
  tbb::enumerable_thread_specific<std::unique_ptr<FrameRenderer>> workers;
  tbb::enumerable_thread_specific<StageTimes> profiles;
  tbb::task_arena arena(s.threads);
  try {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<uint64_t>(s.first, s.end, 1), [&](const tbb::blocked_range<uint64_t>& r) {
        auto& worker = workers.local();
        if (!worker) worker = std::make_unique<FrameRenderer>(hands->right, hands->left, camera, noise, config.amodal);
        std::optional<StageProfile> profile;
        if (options.profile) profile.emplace(profiles.local());
        FrameImages images;
        DatasetFrame frame;
        for (uint64_t i = r.begin(); i != r.end(); ++i) {
          if (options.cancel && options.cancel->load()) {
            stopped = true;
            return;
          }
          if (resume && writer.frame_complete(i)) continue;
          StageScope stage(Stage::kSampling);
          const FrameSpec spec = sampler.frame(config.seed, i);
          stage.next(Stage::kOther);
          worker->render(spec, i, images, frame);
          frame.files = writer.paths(i);
          stage.next(Stage::kWriting);
          writer.write_frame(frame, images);
          if (profile) ++profiles.local().frames;
          rendered.fetch_add(1, std::memory_order_relaxed);
          progress.add();
        }
      });
    });
  } catch (...) {
    if (fresh && rendered.load() == 0) discard_fresh_output(options.out, out_existed);
    throw;
  }
  if (options.profile) s.profile = profiles.combine([](StageTimes a, const StageTimes& b) { return a += b; });
  const double render_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_render).count();
  progress.finish();
  s.rendered = rendered.load();
  s.frames_per_second = render_seconds > 0 ? static_cast<double>(s.rendered) / render_seconds : 0.0;
  if (stopped) {
    s.stopped = "interrupted";
  } else {
    s.counts = writer.finish();
    s.complete = true;
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace handforge::generator
