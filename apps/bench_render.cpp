// handforge bench render: frames per second of the renderer, end to end (the Google Benchmark
// programs under bench/ measure the pieces).
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/verb.h"
#include "render/bench/render_benchmark.h"
#include "render/hand/default_model.h"
#include "render/sensor/camera_presets.h"

namespace handforge::apps {
namespace {

using namespace handforge::render;

struct BenchRenderArgs {
  std::string camera = "icvl";
  std::string model;
  RenderBenchmarkOptions options;
  bool json = false;
};

void run_render(const BenchRenderArgs& args) {
  RenderBenchmarkOptions o = args.options;
  o.camera = camera_preset(args.camera).intrinsics;
  const HandModel model = load_model_or_default(args.model, Side::kRight);
  const RenderBenchmarkResult r = run_render_benchmark(model, o);
  if (args.json) {
    nlohmann::json j = {{"benchmark", o.golden_energy ? "render+golden_energy" : "render"},
                        {"camera", args.camera},
                        {"width", o.camera.width},
                        {"height", o.camera.height},
                        {"frames", r.frames},
                        {"threads", r.threads},
                        {"triangles", r.triangles},
                        {"vertices", r.vertices},
                        {"seconds", r.seconds},
                        {"frames_per_second", r.frames_per_second},
                        {"ms_per_frame", r.ms_per_frame},
                        {"mean_cast_pixels", r.mean_cast_pixels}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << std::fixed << std::setprecision(3) << "render " << args.camera << " "
            << o.camera.width << "x" << o.camera.height << ", " << r.triangles << " triangles, "
            << r.threads << " thread(s): " << std::setprecision(1) << r.frames_per_second
            << " frames/s, " << std::setprecision(3) << r.ms_per_frame << " ms/frame ("
            << r.frames << " frames, " << std::setprecision(0) << r.mean_cast_pixels
            << " rays/frame)\n";
}

const Verb bench_render_verb("bench render", [](CLI::App& bench) {
  auto args = std::make_shared<BenchRenderArgs>();
  auto* render = bench.add_subcommand(
      "render", "Frames per second of pose -> skin -> refit -> rays -> labels over varying poses");
  render->add_option("--camera", args->camera, "Camera preset (see 'handforge cameras')")->capture_default_str();
  render->add_option("--model", args->model, "Hand model file (default: the bundled default hand)");
  render->add_option("--threads", args->options.threads, "Worker threads, each rendering whole frames")
      ->capture_default_str();
  render->add_option("--frames", args->options.frames, "Frames to time (after a short warm-up)")
      ->capture_default_str();
  render->add_option("--distance", args->options.distance_m, "Depth of the palm centre (m)")
      ->capture_default_str();
  render->add_flag("--golden-energy", args->options.golden_energy,
                   "Also evaluate the golden energy of one hypothesis per frame (render-and-compare)");
  render->add_flag("--json", args->json, "Print JSON (frames_per_second, ms_per_frame, triangles, threads, ...)");
  render->callback([args] { run_render(*args); });
});

}  // namespace
}  // namespace handforge::apps
