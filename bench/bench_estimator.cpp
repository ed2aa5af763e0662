// Prediction cost per frame of the estimators at 320 x 240 (ICVL camera) on one core (goals:
// holistic >= 1000 FPS, patch-based >= 100 FPS, LRF >= 2000 FPS; thesis Table
// 6.1: holistic 75, patch-based 8.6, LRF 62.5 FPS).
//   build/release/bench/bench_estimator
// Models and frames: HANDFORGE_BENCH_MODELS (a folder with holistic.model, patch.model, lrf.model,
// hsf.model, segmentation.model, e.g. the ones docs/estimators.md trains) and HANDFORGE_BENCH_DATA (a native
// dataset; its first 100 frames, noisy depth, are estimated in turn). Without them the program
// generates a 300-frame ICVL-like corpus and trains default-shaped forests on it once, cached in
// $TMPDIR/handforge_bench_estimator (takes a few minutes the first time). Tree depth, and so the
// cost, depends on the training set size: report which models were measured.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "estimator/baselines/holistic_forest.h"
#include "estimator/baselines/patch_forest.h"
#include "estimator/hand_centroid.h"
#include "estimator/hsf/hierarchical_sampling_forest.h"
#include "estimator/lrf/latent_regression_forest.h"
#include "estimator/registry/load_estimator.h"
#include "estimator/segmentation/segmentation_forest.h"
#include "estimator/training/label_segmentation.h"
#include "generator/batch/generate.h"

namespace {

using namespace handforge;
using namespace handforge::estimator;

struct Frame {
  cv::Mat1f raw, hand;  // unsegmented noisy depth; the label-segmented hand
};

struct Fixture {
  std::string data, models;
  render::CameraIntrinsics camera;
  std::vector<Frame> frames;
};

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    const std::string cache = (std::filesystem::temp_directory_path() / "handforge_bench_estimator").string();
    x.data = env_or("HANDFORGE_BENCH_DATA", cache + "/data");
    x.models = env_or("HANDFORGE_BENCH_MODELS", cache);
    if (!std::filesystem::exists(x.data + "/dataset.json")) {
      generator::GenerateOptions g;
      g.config_path = std::string(HANDFORGE_SOURCE_DIR) + "/assets/configs/icvl-like.json";
      g.count = 300;
      g.seed = 99;
      g.out = x.data;
      g.progress = false;
      std::cerr << "generating " << x.data << "\n";
      generator::generate(g);
    }
    TrainingFrameOptions o;
    o.depth = DepthSource::kNoisy;
    const TrainingFrames all(x.data, o);
    if (!std::filesystem::exists(x.models + "/holistic.model")) {
      std::cerr << "training " << x.models << "/holistic.model\n";
      train_holistic(all, HolisticOptions())->save(x.models + "/holistic.model");
    }
    if (!std::filesystem::exists(x.models + "/patch.model")) {
      std::cerr << "training " << x.models << "/patch.model\n";
      train_patch(all, PatchOptions())->save(x.models + "/patch.model");
    }
    if (!std::filesystem::exists(x.models + "/lrf.model")) {
      std::cerr << "training " << x.models << "/lrf.model\n";
      train_lrf(all, LrfOptions())->save(x.models + "/lrf.model");
    }
    if (!std::filesystem::exists(x.models + "/hsf.model")) {
      std::cerr << "training " << x.models << "/hsf.model\n";
      train_hsf(all, HsfOptions())->save(x.models + "/hsf.model");
    }
    if (!std::filesystem::exists(x.models + "/segmentation.model")) {
      std::cerr << "training " << x.models << "/segmentation.model\n";
      train_segmentation(all, SegmentationTrainingOptions())->save(x.models + "/segmentation.model");
    }
    o.max_frames = 100;
    const TrainingFrames first(x.data, o);
    x.camera = first.camera();
    x.frames.resize(first.size());
    first.for_each([&](size_t i, const LoadedFrame& f) {
      x.frames[i] = {f.depth_m.clone(), segment_by_labels(f.depth_m, f.labels)};
    });
    return x;
  }();
  return f;
}

void estimate_loop(benchmark::State& state, const std::string& model_file) {
  const Fixture& f = fixture();
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const auto model = load_estimator(f.models + "/" + model_file);
  size_t i = 0;
  for (auto _ : state) {
    const JointEstimate e = model->estimate(f.frames[i++ % f.frames.size()].hand, f.camera);
    benchmark::DoNotOptimize(e.xyz_m[0]);
  }
  state.counters["frames_per_second"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Holistic(benchmark::State& state) { estimate_loop(state, "holistic.model"); }
void BM_Patch(benchmark::State& state) { estimate_loop(state, "patch.model"); }
void BM_Lrf(benchmark::State& state) { estimate_loop(state, "lrf.model"); }

// HSO (thesis Algorithm 9) with M samples per node and N hypotheses: 12 forest descents, 12 M
// silver energies and, for N > 1, N golden-energy renders per hypothesis set.
void BM_Hso(benchmark::State& state) {
  const Fixture& f = fixture();
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  auto model = load_estimator(f.models + "/hsf.model");
  apply_hso_overrides(*model, {.samples = static_cast<int>(state.range(0)), .hypotheses = static_cast<int>(state.range(1))},
                      "hsf.model");
  size_t i = 0;
  for (auto _ : state) {
    const JointEstimate e = model->estimate(f.frames[i++ % f.frames.size()].hand, f.camera);
    benchmark::DoNotOptimize(e.xyz_m[0]);
  }
  state.counters["frames_per_second"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Centroid(benchmark::State& state) {  // the part every baseline shares
  const Fixture& f = fixture();
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(hand_centroid(f.frames[i++ % f.frames.size()].hand, f.camera));
}

void BM_Segmentation(benchmark::State& state) {
  const Fixture& f = fixture();
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const auto seg = load_segmenter(f.models + "/segmentation.model");
  SegmentOptions o;
  o.stride = static_cast<int>(state.range(0));
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(seg->mask(f.frames[i++ % f.frames.size()].raw, f.camera, o).data);
  state.counters["frames_per_second"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_Holistic)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Patch)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Lrf)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Hso)->Args({8, 1})->Args({8, 4})->Args({16, 8})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Centroid)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Segmentation)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
