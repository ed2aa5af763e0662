// FrameSampler::frame (generator/sampling/frame_sampler.h): the per-frame pose, shape, camera and
// background draw that the batch engine makes before every render. It must stay far cheaper than
// rendering the frame (bench_render: milliseconds); goal: <= 500 us per frame.
//   build/release/bench/bench_sampling
#include <benchmark/benchmark.h>

#include "generator/sampling/frame_sampler.h"
#include "render/sensor/camera_presets.h"

namespace {

using namespace handforge;

// Bending postures and a background grid on half the frames, the sampler's costliest draws.
void BM_FrameSamplerFrame(benchmark::State& state) {
  generator::SamplingConfig c;
  c.background.probability = 0.5;
  const generator::FrameSampler sampler(c, render::camera_preset("icvl").intrinsics);
  uint64_t index = 0;
  for (auto _ : state) benchmark::DoNotOptimize(sampler.frame(5, index++).noise_seed);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FrameSamplerFrame)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
