// Golden energy (eq. 7.2) of one pose hypothesis on a 128x128 region, skinning included: the inner
// loop of PSO fitting and HSO (docs/PERFORMANCE.md, "Golden energy"). Rasterized (the default of
// the fit and HSO, render/raster/depth_rasterizer.h) against ray cast (BVH refit + rays), per mesh:
//   build/release/bench/bench_energy
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "render/bench/render_benchmark.h"
#include "render/energy/render_compare.h"
#include "render/hand/default_model.h"

namespace {

using namespace handforge::render;

// A 128x128 camera that the hand at 0.4 m nearly fills, so the whole region is cast.
CameraIntrinsics region_camera() { return {128, 128, 240.0, 240.0, 64.0, 64.0}; }

// range(0): 0 = the default mesh, 1 = the bundled fitting mesh, 2 = the coarse fitting mesh
// (default_model.h); range(1): 1 = rasterized, 0 = ray cast.
void BM_GoldenEnergyHypothesis(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const HandModel fitting = load_fitting_model("", Side::kRight, state.range(0) == 0);
  HandRenderer renderer(state.range(0) == 2 ? *load_coarse_fitting_model(fitting) : fitting);
  const bool rasterize = state.range(1) != 0;
  const CameraIntrinsics camera = region_camera();
  const HandPose truth = benchmark_pose(0, 0.4);
  const cv::Mat1f observed_depth = renderer.render(truth, std::nullopt, camera).image.depth.clone();
  const ObservedDepth observed(observed_depth);
  int i = 0;
  double region = 0;
  for (auto _ : state) {
    HandPose hyp = truth;  // a different hypothesis each time, as a swarm would propose
    hyp.angles[kIndexPipFlex] += 0.01 * (i % 50);
    hyp.translation.x() += 0.0002 * (i % 7);
    const HypothesisEnergy e = hypothesis_energy(renderer, observed, camera, hyp, std::nullopt, rasterize);
    benchmark::DoNotOptimize(e.energy);
    region += e.cast_pixels;
    ++i;
  }
  state.counters["cast_pixels"] = region / std::max(i, 1);
  state.counters["triangles"] = renderer.model().mesh.triangle_count();
}
BENCHMARK(BM_GoldenEnergyHypothesis)
    ->ArgNames({"mesh", "raster"})
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
