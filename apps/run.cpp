// handforge run: the live runner — a model on a depth stream (replayed folder, pipe, OpenNI2),
// with per-frame latency, frames per second and dropped frames.
#include <iostream>

#include "apps/blob_options.h"
#include "apps/hso_options.h"
#include "apps/cancel_on_interrupt.h"
#include "apps/verb.h"
#include "estimator/hsf/hierarchical_sampling_forest.h"
#include "estimator/live/live_runner.h"
#include "estimator/live/openni2_source.h"
#include "estimator/live/source_spec.h"
#include "estimator/registry/load_estimator.h"
#include "render/sensor/camera_presets.h"

namespace handforge::apps {
namespace {

using namespace handforge::estimator;

struct RunArgs {
  std::string model, source, camera, out, segment = "blob", depth;
  BlobOptions blob;
  uint64_t frames = 0;
  int overlay_scale = 2;
  HsoFlags hso;
  bool json = false, quiet = false, temporal = false;
};

void run(const RunArgs& a) {
  SourceOptions so;
  if (!a.camera.empty()) so.camera = render::camera_preset(a.camera).intrinsics;
  if (!a.depth.empty()) so.depth = parse_depth_source(a.depth);
  const auto estimator = load_estimator(a.model);
  a.hso.apply_to(*estimator, a.model);
  const auto source = open_frame_source(a.source, so);
  LiveOptions o;
  o.segmentation = HandSegmentation::from_name(a.segment, "--segment");
  a.blob.apply_to(o.segmentation);
  o.out_dir = a.out;
  o.overlay_scale = a.overlay_scale;
  o.max_frames = a.frames;
  o.progress = !a.quiet && !a.json;
  o.temporal = a.temporal;
  const LiveSummary s = [&] {
    const CancelOnInterrupt interrupt;
    o.cancel = interrupt.flag();
    return run_live(*source, *estimator, o);
  }();
  if (a.json) std::cout << s.to_json().dump(2) << "\n";
  else if (!a.quiet) std::cout << s.brief_report();
}

const Verb run_verb("run", [](CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* run_cmd = app.add_subcommand(
      "run",
      "Run a model live on a depth stream: a source thread delivers frames at the stream's pace, the estimator "
      "takes the newest one (a slower estimator drops frames, never queues them), segments the hand, estimates "
      "the 21 joints, and optionally writes overlays. Reports per-frame latency percentiles (delivery to "
      "estimate), frames per second and dropped frames. Ctrl-C stops cleanly and still prints the summary.\n"
      "Sources:\n"
      "  dir:PATH[:FPS]  a native dataset (its camera; noisy depth unless --depth clean) or a folder of 16-bit "
      "depth PNGs in mm (needs --camera), replayed at FPS (default 30)\n"
      "  pipe:PATH       raw frames from a FIFO or file: W x H uint16 little-endian mm, row-major, no header "
      "(W, H from --camera)\n"
      "  oni:FILE, openni2[:URI]  an OpenNI2 recording or device (" +
          std::string(openni2_available() ? "available in this build" : "not in this build: rebuild with libopenni2-dev") +
          ")");
  run_cmd->add_option("--model", a->model, "Model file written by 'handforge train'")->required();
  run_cmd->add_option("--source", a->source, "Frame source (see above)")->required();
  run_cmd->add_option("--camera", a->camera,
                      "Camera preset of the frames (see 'handforge cameras'): required for pipe: and PNG folders; "
                      "for OpenNI2 it replaces the intrinsics derived from the field of view");
  run_cmd->add_option("--depth", a->depth, "Dataset replay: clean or noisy depth (default: noisy when present)")
      ->check(CLI::IsMember({"clean", "noisy"}));
  run_cmd->add_option("--segment", a->segment,
                      "Hand segmentation: blob (nearest connected blob within --band of the nearest depth, wrist cut at "
                      "--hand-length), none "
                      "(frames already segmented), or a segmentation model file (handforge train --kind segmentation)")
      ->capture_default_str();
  a->blob.add_to(*run_cmd);
  run_cmd->add_option("--out", a->out,
                      "Write an overlay PNG per estimated frame (<index>.png) and estimates.jsonl (joints, latency)");
  run_cmd->add_option("--overlay-scale", a->overlay_scale, "Magnification of the overlays (1..8)")->capture_default_str();
  a->hso.add_to(*run_cmd);
  run_cmd->add_flag("--temporal", a->temporal,
                    "hsf models: the temporal term of HSO (thesis section 7.6.1): each node also scores the partial "
                    "pose chosen for the last estimated frame (none after a frame without a hand)");
  run_cmd->add_option("--frames", a->frames, "Stop after this many source frames (0 = until the source ends)")
      ->capture_default_str();
  run_cmd->add_flag("--json", a->json,
                    "Print the summary as JSON: frames_read, frames_estimated, frames_dropped, fps, latency_ms "
                    "{p50, p90, p99, mean, max}, processing_ms, stop_reason");
  run_cmd->add_flag("--quiet", a->quiet, "No progress lines and no summary");
  run_cmd->callback([a] { run(*a); });
});

}  // namespace
}  // namespace handforge::apps
