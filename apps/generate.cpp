// handforge generate: batch-renders a training corpus (dataset format v1 or WebDataset tars) from a
// generator config, resumably and deterministically (generator/batch/generate.h).
#include <algorithm>
#include <iomanip>
#include <iostream>

#include "apps/cancel_on_interrupt.h"
#include "apps/verb.h"
#include "core/error.h"
#include "core/stage_profile.h"
#include "generator/batch/generate.h"

namespace handforge::apps {
namespace {

using namespace handforge::generator;

struct GenerateArgs {
  GenerateOptions options;
  std::string shard;
  bool exr = false, amodal = false, quiet = false, profile = false;
  std::optional<int64_t> count;
};

// The --profile table: each stage's thread CPU time per frame, then their sum beside the rendering
// wall time times the threads (on an idle machine nearly equal; the difference is waiting: file
// system, scheduler, other processes on the cores).
void print_profile(const StageTimes& t, const GenerateSummary& s) {
  const double frames = static_cast<double>(std::max<uint64_t>(t.frames, 1));
  const double total = t.total();
  std::cout << "profile: thread CPU time per frame over " << t.frames << " frames (threads: " << s.threads << ")\n"
            << std::fixed;
  for (int i = 0; i < kStageCount; ++i)
    std::cout << "  " << std::left << std::setw(30) << stage_name(static_cast<Stage>(i)) << std::right
              << std::setw(8) << std::setprecision(3) << 1e3 * t.seconds[i] / frames << " ms"
              << std::setw(7) << std::setprecision(1) << (total > 0 ? 100.0 * t.seconds[i] / total : 0.0)
              << " %\n";
  const double wall = s.frames_per_second > 0 ? static_cast<double>(s.rendered) / s.frames_per_second : 0.0;
  std::cout << "  " << std::left << std::setw(30) << "total" << std::right << std::setw(8)
            << std::setprecision(3) << 1e3 * total / frames << " ms  (rendering wall time x threads: "
            << 1e3 * wall * s.threads / frames << " ms per frame)\n";
}

void run(GenerateArgs& a) {
  GenerateOptions& o = a.options;
  if (!a.shard.empty()) o.shard = parse_shard(a.shard);
  if (a.exr) o.exr = true;
  if (a.amodal) o.amodal = true;
  o.count = a.count;
  o.progress = !a.quiet;
  o.profile = a.profile;
  const GenerateSummary s = [&] {
    const CancelOnInterrupt interrupt;
    o.cancel = interrupt.flag();
    return generate(o);
  }();
  if (!s.stopped.empty())
    throw Error(s.out + ": " + s.stopped + " after " + std::to_string(s.kept + s.rendered) + " of " +
                std::to_string(s.end - s.first) + " frames; run the same command again to resume");
  if (s.profile) print_profile(*s.profile, s);
  if (a.quiet) return;
  if (s.already_complete) {
    std::cout << s.out << ": already complete (" << s.counts.frames << " frames, fingerprint "
              << s.fingerprint << ")\n";
    return;
  }
  std::cout << "generated " << s.out << ": frames [" << s.first << ", " << s.end << ") of " << s.count
            << ", " << s.rendered << " rendered" << (s.kept ? ", " + std::to_string(s.kept) + " kept from an interrupted run" : "")
            << ", " << s.threads << " threads, " << std::fixed << std::setprecision(2) << s.seconds
            << " s total (" << s.setup_seconds << " s before the first frame: config, hand model"
            << (s.kept ? ", resume scan" : "") << "), " << std::setprecision(1) << s.frames_per_second
            << " frames/s rendered and written, fingerprint " << s.fingerprint << "\n";
}

const Verb generate_verb("generate", [](CLI::App& app) {
  auto a = std::make_shared<GenerateArgs>();
  GenerateOptions& o = a->options;
  auto* cmd = app.add_subcommand(
      "generate",
      "Batch-render a labelled training corpus into --out: a native dataset folder (dataset.json, "
      "frames.jsonl, depth/ clean and noisy 16-bit mm PNG, label/ 8-bit PNG, optional exr/ and amodal/; see "
      "docs/formats.md) or WebDataset tar shards. Frame i depends only on (config, seed, i): the same "
      "command writes the same bytes at any --threads, any --shard split, and after an interruption "
      "(Ctrl-C or kill -9: run the same command again to resume; complete frames are kept). A folder "
      "holding a different dataset is refused.");
  cmd->add_option("--config", o.config_path,
                  "Generator config JSON (count, seed, camera, noise, model, output, sampling; see "
                  "docs/formats.md; examples in share/handforge/configs/ of an install, assets/configs/ of "
                  "a checkout). Default: built-in defaults")
      ->check(CLI::ExistingFile);
  cmd->add_option("--count", a->count, "Frames in the run (overrides the config's count)");
  cmd->add_option("--camera", o.camera, "Camera preset (see 'handforge cameras'; overrides the config)");
  cmd->add_option("--width", o.intrinsics.width, "Override the image width (px)");
  cmd->add_option("--height", o.intrinsics.height, "Override the image height (px)");
  cmd->add_option("--fx", o.intrinsics.fx, "Override the focal length fx (px)");
  cmd->add_option("--fy", o.intrinsics.fy, "Override the focal length fy (px)");
  cmd->add_option("--cx", o.intrinsics.cx, "Override the principal point cx (px)");
  cmd->add_option("--cy", o.intrinsics.cy, "Override the principal point cy (px)");
  cmd->add_option("--noise", o.noise,
                  "Noise of the noisy depth: preset (the camera preset's model), none, "
                  "structured-light or tof (overrides the config's kind, keeps its noise parameters); clean depth "
                  "and labels are always written")
      ->check(CLI::IsMember({"preset", "none", "structured-light", "tof"}));
  cmd->add_option("--seed", o.seed, "Run seed (overrides the config's seed)");
  cmd->add_option("--threads", o.threads, "Worker threads, 0 = all cores (the output does not depend on it)")
      ->capture_default_str();
  cmd->add_option("--shard", a->shard,
                  "K/N: write only shard K (0-based, 0 <= K < N) of N contiguous parts of the frame "
                  "range [0, count); join them with 'handforge dataset merge'");
  cmd->add_option("--out", o.out, "Output folder (created; resumed when it holds this run)")->required();
  cmd->add_option("--format", o.format, "native (folder, docs/formats.md) or webdataset (tar shards)")
      ->check(CLI::IsMember({"native", "webdataset"}));
  cmd->add_option("--frames-per-shard", o.frames_per_shard, "Frames per WebDataset tar (overrides the config)");
  cmd->add_flag("--exr", a->exr, "Also write exr/<id>.exr (Z m, label, mask, metadata; native format)");
  cmd->add_flag("--amodal", a->amodal,
                "Also write the amodal part masks: amodal/<id>.png (<id>.amodal.png in tar shards), "
                "16-bit PNG whose bit k-1 is set where hand part k (1-16) projects, visible or "
                "hidden; config key output.amodal (docs/formats.md)");
  cmd->add_flag("--quiet", a->quiet, "No progress and no summary (errors are still printed)");
  cmd->add_flag("--profile", a->profile,
                "Time every rendered frame's stages (sampling, skinning, BVH refit, forearm, coverage, "
                "primary rays, noise, PNG encoding, file writing) on each worker thread and print a table "
                "of thread CPU time per frame at the end, also with --quiet. The written files are the same "
                "bytes with or without it");
  cmd->callback([a] { run(*a); });
});

}  // namespace
}  // namespace handforge::apps
