// handforge bench estimate: frames per second of a trained estimator on a dataset's frames.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/blob_options.h"
#include "apps/hso_options.h"
#include "apps/verb.h"
#include "estimator/eval/estimate_benchmark.h"
#include "estimator/hsf/hierarchical_sampling_forest.h"
#include "estimator/registry/load_estimator.h"

namespace handforge::apps {
namespace {

using namespace handforge::estimator;

struct BenchEstimateArgs {
  std::string model, data, depth, segment = "labels";
  EstimateBenchmarkOptions options;
  BlobOptions blob;
  HsoFlags hso;
  bool json = false;
};

void run_estimate(const BenchEstimateArgs& a) {
  EstimateBenchmarkOptions o = a.options;
  if (!a.depth.empty()) o.depth = parse_depth_source(a.depth);
  o.segmentation = HandSegmentation::from_name(a.segment, "--segment");
  a.blob.apply_to(o.segmentation);
  const auto estimator = load_estimator(a.model);
  a.hso.apply_to(*estimator, a.model);
  const EstimateBenchmarkResult r = run_estimate_benchmark(*estimator, a.data, o);
  if (a.json) {
    const nlohmann::ordered_json j = {{"benchmark", "estimate"}, {"estimator", r.estimator}, {"model", a.model},
                                      {"data", a.data}, {"depth", r.depth}, {"width", r.width}, {"height", r.height},
                                      {"frames", r.frames}, {"estimates", r.estimates}, {"threads", r.threads},
                                      {"seconds", r.seconds}, {"frames_per_second", r.frames_per_second},
                                      {"ms_per_frame", r.ms_per_frame}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << std::fixed << "estimate " << r.estimator << " " << r.width << "x" << r.height << ", " << r.threads
            << " thread(s): " << std::setprecision(1) << r.frames_per_second << " frames/s, " << std::setprecision(3)
            << r.ms_per_frame << " ms/frame per thread (" << r.estimates << " estimates of " << r.frames << " "
            << r.depth << " frames)\n";
}

const Verb bench_estimate_verb("bench estimate", [](CLI::App& bench) {
  auto a = std::make_shared<BenchEstimateArgs>();
  auto* cmd = bench.add_subcommand(
      "estimate",
      "Frames per second of a trained estimator alone: the dataset's frames are decoded and segmented first (not "
      "timed), then estimated repeatedly for at least --seconds");
  cmd->add_option("--model", a->model, "Model file written by 'handforge train'")->required();
  cmd->add_option("--data", a->data, "Native dataset folder whose frames are estimated")->required();
  cmd->add_option("--depth", a->depth, "clean or noisy depth (default: noisy when the dataset has it)")
      ->check(CLI::IsMember({"clean", "noisy"}));
  cmd->add_option("--segment", a->segment, "Segmentation before timing (not timed): labels (ground truth), blob, none or a segmentation model file")
      ->capture_default_str();
  a->blob.add_to(*cmd);
  a->hso.add_to(*cmd);
  cmd->add_option("--frames", a->options.max_frames, "Frames loaded (first N of the dataset; 0 = all)")
      ->capture_default_str();
  cmd->add_option("--threads", a->options.threads, "Threads, each estimating whole frames (the thesis' figures: 1)")
      ->capture_default_str();
  cmd->add_option("--seconds", a->options.min_seconds, "Time at least this long (s)")->capture_default_str();
  cmd->add_flag("--json", a->json, "Print JSON (frames_per_second, ms_per_frame, frames, threads, ...)");
  cmd->callback([a] { run_estimate(*a); });
});

}  // namespace
}  // namespace handforge::apps
