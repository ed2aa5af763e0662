// Golden energy (eq. 7.2) of one pose hypothesis on a 128x128 region, including skinning and BVH
// refit: the inner loop of PSO fitting and HSO (issue goal: <= 1 ms on one core).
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

// range(0): 0 = the default mesh, 1 = the bundled fitting mesh (default_model.h).
void BM_GoldenEnergyHypothesis(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  HandRenderer renderer(load_fitting_model("", Side::kRight, state.range(0) == 0));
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
    const HypothesisEnergy e = hypothesis_energy(renderer, observed, camera, hyp, std::nullopt);
    benchmark::DoNotOptimize(e.energy);
    region += e.cast_pixels;
    ++i;
  }
  state.counters["cast_pixels"] = region / std::max(i, 1);
  state.counters["triangles"] = renderer.model().mesh.triangle_count();
}
BENCHMARK(BM_GoldenEnergyHypothesis)->ArgName("fitting_mesh")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
