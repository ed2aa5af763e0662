// handforge generate: batch-renders a training corpus (dataset format v1 or WebDataset tars) from a
// generator config, resumably and deterministically (generator/batch/generate.h).
#include <iomanip>
#include <iostream>

#include "apps/cancel_on_interrupt.h"
#include "apps/verb.h"
#include "core/error.h"
#include "generator/batch/generate.h"

namespace handforge::apps {
namespace {

using namespace handforge::generator;

struct GenerateArgs {
  GenerateOptions options;
  std::string shard;
  bool exr = false, amodal = false, quiet = false;
  std::optional<int64_t> count;
};

void run(GenerateArgs& a) {
  GenerateOptions& o = a.options;
  if (!a.shard.empty()) o.shard = parse_shard(a.shard);
  if (a.exr) o.exr = true;
  if (a.amodal) o.amodal = true;
  o.count = a.count;
  o.progress = !a.quiet;
  const GenerateSummary s = [&] {
    const CancelOnInterrupt interrupt;
    o.cancel = interrupt.flag();
    return generate(o);
  }();
  if (!s.stopped.empty())
    throw Error(s.out + ": " + s.stopped + " after " + std::to_string(s.kept + s.rendered) + " of " +
                std::to_string(s.end - s.first) + " frames; run the same command again to resume");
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
  cmd->callback([a] { run(*a); });
});

}  // namespace
}  // namespace handforge::apps
